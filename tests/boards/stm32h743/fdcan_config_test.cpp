// FDCAN bit timing, message RAM layout, filter and Tx/Rx element encodings.
#include <gtest/gtest.h>
#include <vector>

#include "boards/stm32h743/board.hpp"
#include "boards/stm32h743/drivers/fdcan_config.hpp"

namespace windhover::boards::stm32h743 {
namespace {

TEST(Stm32FdcanBitTiming, OneMbitFrom80MHzIs80QuantaSampledAt87Point5Percent) {
  const auto t = nominal_bit_timing(80'000'000U, 1'000'000U, 875U);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->prescaler, 1U);
  EXPECT_EQ(t->tq_per_bit(), 80U);
  EXPECT_EQ(t->tseg1_tq, 69U);
  EXPECT_EQ(t->tseg2_tq, 10U);
  EXPECT_EQ(t->sjw_tq, 10U);
  EXPECT_EQ(t->sample_point_permille(), 875U);
  // NBTP holds each value minus one: NSJW 9, NBRP 0, NTSEG1 68, NTSEG2 9.
  EXPECT_EQ(t->nbtp(), (9U << 25) | (0U << 16) | (68U << 8) | 9U);
  EXPECT_EQ(Board::kCanTiming->nbtp(), t->nbtp());
}

struct TimingCase {
  std::uint32_t kernel_hz;
  std::uint32_t bitrate;
  std::uint32_t prescaler;
  std::uint32_t tq;
  std::uint32_t sample_point_permille;
};

TEST(Stm32FdcanBitTiming, EveryDroneCanRateFromCommonKernelClocks) {
  const TimingCase cases[] = {
      {80'000'000U, 500'000U, 1U, 160U, 875U},
      {80'000'000U, 250'000U, 2U, 160U, 875U},  // 320 quanta would need tseg1 = 279 > 256
      {80'000'000U, 125'000U, 4U, 160U, 875U},
      {25'000'000U, 1'000'000U, 1U, 25U, 880U},  // 22/25: the closest a 25-quantum bit gets
      {8'000'000U, 1'000'000U, 1U, 8U, 750U},    // phase 2 is at least 2 quanta (ISO 11898-1)
  };
  for (const TimingCase& c : cases) {
    const auto t = nominal_bit_timing(c.kernel_hz, c.bitrate);
    ASSERT_TRUE(t.has_value()) << c.kernel_hz << " " << c.bitrate;
    EXPECT_EQ(t->prescaler, c.prescaler) << c.kernel_hz << " " << c.bitrate;
    EXPECT_EQ(t->tq_per_bit(), c.tq) << c.kernel_hz << " " << c.bitrate;
    EXPECT_EQ(t->sample_point_permille(), c.sample_point_permille) << c.kernel_hz << " " << c.bitrate;
    EXPECT_EQ(static_cast<std::uint64_t>(c.kernel_hz),
              static_cast<std::uint64_t>(t->prescaler) * t->tq_per_bit() * c.bitrate);
    EXPECT_LE(t->sjw_tq, t->tseg2_tq);
  }
}

TEST(Stm32FdcanBitTiming, NoTimingWhenTheKernelClockCannotMakeTheRate) {
  EXPECT_FALSE(nominal_bit_timing(12'500'000U, 1'000'000U).has_value());  // 12.5 quanta
  EXPECT_FALSE(nominal_bit_timing(7'000'000U, 1'000'000U).has_value());   // 7 quanta: too few
  EXPECT_FALSE(nominal_bit_timing(80'000'000U, 0U).has_value());
}

TEST(Stm32FdcanMessageRam, BoardLayoutPacksFiltersRxFifoAndTxBuffers) {
  const MessageRamLayout l = layout_message_ram(Board::kCanRam);  // 8 ext filters, 32 Rx, 16 Tx
  ASSERT_TRUE(l.ok);
  EXPECT_EQ(l.standard_filter_word, 0U);
  EXPECT_EQ(l.extended_filter_word, 0U);
  EXPECT_EQ(l.rx_fifo0_word, 16U);          // 8 x 2 words
  EXPECT_EQ(l.tx_buffer_word, 16U + 128U);  // 32 x 4 words
  EXPECT_EQ(l.end_word, 144U + 64U);        // 16 x 4 words
  // A second instance placed after the first.
  const MessageRamLayout second = layout_message_ram({l.end_word, 2U, 4U, 16U, 8U});
  ASSERT_TRUE(second.ok);
  EXPECT_EQ(second.standard_filter_word, 208U);
  EXPECT_EQ(second.extended_filter_word, 210U);
  EXPECT_EQ(second.rx_fifo0_word, 218U);
  EXPECT_EQ(second.tx_buffer_word, 282U);
  EXPECT_EQ(second.end_word, 314U);
}

TEST(Stm32FdcanMessageRam, RefusesWhatDoesNotFitTheRamOrTheRegisters) {
  EXPECT_TRUE(layout_message_ram({0U, 128U, 64U, 64U, 32U}).ok);  // 128 + 128 + 256 + 128 words
  EXPECT_FALSE(layout_message_ram({2500U, 0U, 0U, 0U, 16U}).ok);  // past 2560 words
  EXPECT_FALSE(layout_message_ram({0U, 0U, 65U, 0U, 0U}).ok);
  EXPECT_FALSE(layout_message_ram({0U, 0U, 0U, 65U, 0U}).ok);
  EXPECT_FALSE(layout_message_ram({0U, 0U, 0U, 0U, 33U}).ok);
}

TEST(Stm32FdcanFilters, DroneCanMessageFilterMatchesOneTypeFromAnyNode) {
  const ExtendedFilter f = dronecan_message_filter(20917U);
  const auto matches = [&](std::uint32_t id) { return (id & f.mask) == (f.id & f.mask); };
  // priority 8, type 20917, message, source 20 / 21
  EXPECT_TRUE(matches((8U << 24) | (20917U << 8) | 20U));
  EXPECT_TRUE(matches((31U << 24) | (20917U << 8) | 21U));
  EXPECT_FALSE(matches((8U << 24) | (1030U << 8) | 20U));
  EXPECT_FALSE(matches((8U << 24) | (20917U << 8) | (1U << 7) | 20U));  // a service frame
  const auto element = extended_filter_element(f);
  EXPECT_EQ(fdcan::kXfeF0Efec.get(element[0]), fdcan::kFilterConfigFifo0);
  EXPECT_EQ(fdcan::kXfeF0Efid1.get(element[0]), 20917U << 8);
  EXPECT_EQ(fdcan::kXfeF1Eft.get(element[1]), fdcan::kFilterTypeClassic);
  EXPECT_EQ(fdcan::kXfeF1Efid2.get(element[1]), f.mask);
}

TEST(Stm32FdcanFilters, DroneCanServiceFilterMatchesRequestsToThisNodeOnly) {
  const ExtendedFilter f = dronecan_service_filter(10U);
  const auto matches = [&](std::uint32_t id) { return (id & f.mask) == (f.id & f.mask); };
  // GetNodeInfo (type 1) request from node 20 to node 10: service type 23:16, request bit 15,
  // destination 14:8, service bit 7, source 6:0.
  EXPECT_TRUE(matches((30U << 24) | (1U << 16) | (1U << 15) | (10U << 8) | (1U << 7) | 20U));
  EXPECT_FALSE(matches((30U << 24) | (1U << 16) | (1U << 15) | (11U << 8) | (1U << 7) | 20U));
}

TEST(Stm32FdcanElements, TxElementCarriesIdDlcAndLittleEndianData) {
  hal::CanFrame frame;
  frame.id = 0x1F123456U;
  frame.extended = true;
  frame.dlc = 7;
  frame.data = {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x00};
  const ElementWords e = tx_element(frame);
  EXPECT_EQ(e.words[0], fdcan::kElementXtd | 0x1F123456U);
  EXPECT_EQ(e.words[1], 7U << 16);  // DLC 7, classic (FDF = BRS = 0), no Tx event
  EXPECT_EQ(e.words[2], 0x44332211U);
  EXPECT_EQ(e.words[3], 0x00776655U);

  hal::CanFrame standard;
  standard.id = 0x123U;
  standard.extended = false;
  EXPECT_EQ(tx_element(standard).words[0], 0x123U << 18);
}

TEST(Stm32FdcanElements, RxElementBecomesAFrameAndRemoteOrFdElementsAreNot) {
  std::array<std::uint32_t, 4> words{fdcan::kElementXtd | 0x0C7D0614U, (8U << 16) | 0x1234U, 0x04030201U, 0x08070605U};
  hal::CanFrame f;
  ASSERT_EQ(rx_frame(words, f), RxElementKind::kClassic);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x0C7D0614U);
  EXPECT_EQ(f.dlc, 8U);
  EXPECT_EQ(std::vector<std::uint8_t>(f.data.begin(), f.data.begin() + 8),
            (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6, 7, 8}));

  words[1] = 3U << 16;
  ASSERT_EQ(rx_frame(words, f), RxElementKind::kClassic);
  EXPECT_EQ(f.dlc, 3U);
  EXPECT_EQ(std::vector<std::uint8_t>(f.data.begin(), f.data.begin() + 8),
            (std::vector<std::uint8_t>{1, 2, 3, 0, 0, 0, 0, 0}));

  words[1] = 12U << 16;  // classic DLC 12 means 8 bytes
  ASSERT_EQ(rx_frame(words, f), RxElementKind::kClassic);
  EXPECT_EQ(f.dlc, 8U);

  words[1] = (8U << 16) | fdcan::kRxR1Fdf;
  EXPECT_EQ(rx_frame(words, f), RxElementKind::kFd);
  words[1] = 8U << 16;
  words[0] |= fdcan::kElementRtr;
  EXPECT_EQ(rx_frame(words, f), RxElementKind::kRemote);
}

}  // namespace
}  // namespace windhover::boards::stm32h743
