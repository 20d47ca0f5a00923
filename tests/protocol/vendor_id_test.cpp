// The project's vendor data type IDs against the ones the public DroneCAN DSDL already uses.
//
// A vendor ID is only safe where no published definition has it: on a bus that also carries that
// vendor's devices one message would be read as the other, and a decoder that loads the public
// DSDL cannot load our namespace next to it. The taken IDs are in
// tests/protocol/data/dronecan_vendor_ids_taken.txt (with their source); the project's types are
// the .uavcan files under firmware/protocol/dsdl/windhover/, whose file names carry the IDs.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/protocol/messages/standard_types.hpp"
#include "tools/candump/dsdl_signature.hpp"

namespace windhover::tools::dsdl {
namespace {

namespace fs = std::filesystem;

// DroneCAN (UAVCAN v0) leaves these message IDs to vendors.
constexpr std::uint32_t kVendorMessageIdMin = 20000U;
constexpr std::uint32_t kVendorMessageIdMax = 21000U;

// ID -> type name of every line "ID TYPE" of the data file; a malformed line fails the test.
std::map<std::uint32_t, std::string> taken_vendor_ids() {
  const fs::path file = fs::path(WINDHOVER_PROTOCOL_TEST_DATA_DIR) / "dronecan_vendor_ids_taken.txt";
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << "cannot open " << file;
  std::map<std::uint32_t, std::string> taken;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::istringstream fields(line);
    std::uint32_t id = 0;
    std::string type;
    std::string extra;
    if (!(fields >> id >> type) || (fields >> extra)) {
      ADD_FAILURE() << file << ":" << line_number << ": expected 'ID TYPE', got '" << line << "'";
      continue;
    }
    EXPECT_TRUE(taken.emplace(id, type).second) << file << ":" << line_number << ": ID " << id << " listed twice";
  }
  return taken;
}

struct VendorType {
  fs::path file;
  TypeInfo info;
};

std::vector<VendorType> project_vendor_types() {
  NamespaceSet namespaces = NamespaceSet::from_dsdl_dir(WINDHOVER_DSDL_DIR);
  std::vector<VendorType> types;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(WINDHOVER_DSDL_DIR) / "windhover")) {
    if (entry.is_regular_file() && entry.path().extension() == ".uavcan") {
      types.push_back({entry.path(), namespaces.type_of_file(entry.path())});
    }
  }
  return types;
}

TEST(VendorDataTypeIds, TheTakenListIsReadWhole) {
  // Guards the test below against passing on an empty or misread list.
  const std::map<std::uint32_t, std::string> taken = taken_vendor_ids();
  EXPECT_EQ(taken.size(), 33U);
  ASSERT_EQ(taken.count(20100U), 1U);
  EXPECT_EQ(taken.at(20100U), "com.hobbywing.esc.RawCommand");
  for (const auto& [id, type] : taken) {
    EXPECT_GE(id, kVendorMessageIdMin) << type;
    EXPECT_LE(id, kVendorMessageIdMax) << type;
  }
}

TEST(VendorDataTypeIds, NoProjectTypeUsesAnIdThePublicDsdlHasTaken) {
  const std::map<std::uint32_t, std::string> taken = taken_vendor_ids();
  const std::vector<VendorType> types = project_vendor_types();
  ASSERT_FALSE(types.empty()) << "no .uavcan files under " << WINDHOVER_DSDL_DIR << "/windhover";
  for (const VendorType& t : types) {
    SCOPED_TRACE(t.file.string());
    if (!t.info.default_data_type_id) {
      continue;  // a nested type without an ID of its own is never sent on its own
    }
    const std::uint32_t id = *t.info.default_data_type_id;
    // The list covers messages only; a vendor service would need the taken service IDs first.
    ASSERT_FALSE(t.info.service) << t.info.full_name << " is a service: add the public DSDL's taken vendor service "
                                 << "IDs to the data file and check them here";
    EXPECT_GE(id, kVendorMessageIdMin) << t.info.full_name << " is outside the vendor range";
    EXPECT_LE(id, kVendorMessageIdMax) << t.info.full_name << " is outside the vendor range";
    if (const auto clash = taken.find(id); clash != taken.end()) {
      ADD_FAILURE() << t.info.full_name << " uses data type ID " << id << ", which the public DSDL gives to "
                    << clash->second;
    }
  }
}

TEST(VendorDataTypeIds, TheFirmwareSendsVehicleStateOnAFreeId) {
  // The C++ constant is what goes on the bus; the signature test pins it to the DSDL file name.
  const std::map<std::uint32_t, std::string> taken = taken_vendor_ids();
  EXPECT_EQ(taken.count(dronecan::VehicleState::kDataTypeId), 0U)
      << "VehicleState::kDataTypeId " << dronecan::VehicleState::kDataTypeId << " is taken";
}

TEST(VendorDataTypeIds, TheFirmwareSendsExternalPoseOnAFreeId) {
  const std::map<std::uint32_t, std::string> taken = taken_vendor_ids();
  EXPECT_EQ(taken.count(dronecan::ExternalPose::kDataTypeId), 0U)
      << "ExternalPose::kDataTypeId " << dronecan::ExternalPose::kDataTypeId << " is taken";
  EXPECT_NE(dronecan::ExternalPose::kDataTypeId, dronecan::VehicleState::kDataTypeId);
}

TEST(VendorDataTypeIds, ProjectVendorTypesHaveDistinctIds) {
  // Two project types on one ID would be read as each other just as a clash with another vendor.
  std::map<std::uint32_t, std::string> seen;
  for (const VendorType& t : project_vendor_types()) {
    if (t.info.default_data_type_id) {
      const auto [it, inserted] = seen.emplace(*t.info.default_data_type_id, t.info.full_name);
      EXPECT_TRUE(inserted) << t.info.full_name << " and " << it->second << " share data type ID " << it->first;
    }
  }
  EXPECT_EQ(seen.size(), 2U);  // VehicleState, ExternalPose
}

}  // namespace
}  // namespace windhover::tools::dsdl
