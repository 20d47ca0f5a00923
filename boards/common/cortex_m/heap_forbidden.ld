/* Included by every Cortex-M board's linker script. The firmware allocates nothing: nothing in
 * the image may need _sbrk (malloc, newlib stdio, std::string, ...). If anything references it,
 * the link stops here with an error naming the rule; boards/cmake/check_image.cmake also fails
 * the build if malloc, free or operator new appear in the linked image by any other way. */
PROVIDE(_sbrk = __windhover_rule_no_heap__sbrk_or_malloc_was_linked);
PROVIDE(sbrk = __windhover_rule_no_heap__sbrk_or_malloc_was_linked);
