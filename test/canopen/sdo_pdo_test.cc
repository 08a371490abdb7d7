// SDO client against the SDO server over the in-memory bus, and PDO packing with a
// mapping configured through SDO, frame by frame.
#include <gtest/gtest.h>

#include "canopen/cia402.h"
#include "canopen/memory_bus.h"
#include "canopen/object_dictionary.h"
#include "canopen/pdo.h"
#include "canopen/sdo_client.h"

namespace occ::canopen {
namespace {

constexpr uint8_t kNode = 3;

ObjectDictionary MakeDrive() {
  ObjectDictionary od;
  od.Add(cia402::kModesOfOperation, 0, 1, 0, Access::kReadWrite,
         [](uint32_t v) { return (v == 9 || v == 0) ? 0u : sdo_abort::kValueRange; });
  od.Add(cia402::kStatusword, 0, 2, 0x0250, Access::kReadOnly);
  od.Add(cia402::kRatedCurrent, 0, 4, 1740);
  return od;
}

// Moves frames between client and server until both are quiet.
void Pump(SdoClient& client, MemoryEndpoint& master, MemoryEndpoint& drive, ObjectDictionary& od,
          int64_t now_us) {
  for (int i = 0; i < 100; ++i) {
    bool any = false;
    if (auto f = client.Poll(now_us)) {
      master.Send(*f);
      any = true;
    }
    while (auto f = drive.Receive()) {
      if (auto r = ServeSdo(od, kNode, *f)) drive.Send(*r);
      any = true;
    }
    while (auto f = master.Receive()) {
      client.OnFrame(*f);
      any = true;
    }
    if (!any) return;
  }
}

TEST(SdoClientServer, DownloadThenUploadRoundTrip) {
  MemoryBus bus;
  auto master = bus.Attach();
  auto drive = bus.Attach();
  ObjectDictionary od = MakeDrive();
  SdoClient client(kNode, 10000);
  client.Download(cia402::kModesOfOperation, 0, 9, 1);
  client.Upload(cia402::kRatedCurrent, 0);
  client.Upload(cia402::kStatusword, 0);
  Pump(client, *master, *drive, od, 0);
  EXPECT_FALSE(client.Failed()) << client.failure();
  EXPECT_FALSE(client.Busy());
  EXPECT_EQ(od.Get(cia402::kModesOfOperation, 0), 9u);
  EXPECT_EQ(client.Uploaded(cia402::kRatedCurrent, 0), 1740u);
  EXPECT_EQ(client.Uploaded(cia402::kStatusword, 0), 0x0250u);
  // Six frames: three requests, three responses, strictly alternating.
  ASSERT_EQ(bus.log().size(), 6u);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(bus.log()[i].id, (i % 2 ? 0x580u : 0x600u) + kNode);
}

TEST(SdoClientServer, OutOfRangeValueIsAbortedAndStopsTheQueue) {
  MemoryBus bus;
  auto master = bus.Attach();
  auto drive = bus.Attach();
  ObjectDictionary od = MakeDrive();
  SdoClient client(kNode, 10000);
  client.Download(cia402::kModesOfOperation, 0, 3, 1);  // profile velocity: refused here
  client.Upload(cia402::kRatedCurrent, 0);
  Pump(client, *master, *drive, od, 0);
  EXPECT_TRUE(client.Failed());
  EXPECT_NE(client.failure().find("0x6060:00 abort 0x06090030"), std::string::npos)
      << client.failure();
  EXPECT_EQ(od.Get(cia402::kModesOfOperation, 0), 0u);
  EXPECT_FALSE(client.Uploaded(cia402::kRatedCurrent, 0));
  EXPECT_EQ(bus.log().size(), 2u);
}

TEST(SdoServer, AbortCodesForReadOnlyMissingObjectAndSubindexAndLength) {
  ObjectDictionary od = MakeDrive();
  EXPECT_EQ(od.Write(cia402::kStatusword, 0, 1, 2), sdo_abort::kReadOnly);
  EXPECT_EQ(od.Write(0x5000, 0, 1, 2), sdo_abort::kNoObject);
  EXPECT_EQ(od.Write(cia402::kRatedCurrent, 1, 1, 4), sdo_abort::kNoSubindex);
  EXPECT_EQ(od.Write(cia402::kRatedCurrent, 0, 1, 2), sdo_abort::kLengthMismatch);
  Sdo up;
  up.kind = SdoKind::kUploadRequest;
  up.index = 0x5000;
  const auto reply = ServeSdo(od, kNode, MakeSdo(kNode, up));
  ASSERT_TRUE(reply);
  const auto p = ParseSdo(*reply);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->kind, SdoKind::kAbort);
  EXPECT_EQ(p->value, sdo_abort::kNoObject);
  // A request for another node is not answered.
  EXPECT_FALSE(ServeSdo(od, kNode + 1, MakeSdo(kNode, up)));
}

TEST(SdoClient, TimeoutSendsAbortToServerAndFails) {
  SdoClient client(kNode, 5000);
  client.Download(cia402::kModesOfOperation, 0, 9, 1);
  ASSERT_TRUE(client.Poll(0));
  EXPECT_FALSE(client.Poll(4999));
  const auto abort = client.Poll(5000);
  ASSERT_TRUE(abort);
  EXPECT_EQ(abort->id, 0x600u + kNode);
  const auto p = ParseSdo(*abort);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->kind, SdoKind::kAbort);
  EXPECT_EQ(p->value, sdo_abort::kTimeout);
  EXPECT_TRUE(client.Failed());
}

TEST(Pdo, RpdoOfControlwordAndTargetVelocityPacksSixBytes) {
  PdoMapping map{{{cia402::kControlword, 0, 16}, {cia402::kTargetVelocity, 0, 32}}};
  ASSERT_TRUE(map.Valid());
  EXPECT_EQ(map.Bytes(), 6);
  const int32_t target = -123456;
  const CanFrame f = PackPdo(0x201, map, {0x000F, static_cast<uint32_t>(target)});
  EXPECT_EQ(f.id, 0x201u);
  ASSERT_EQ(f.dlc, 6);
  EXPECT_EQ(f.data[0], 0x0F);
  EXPECT_EQ(f.data[1], 0x00);
  // -123456 = 0xFFFE1DC0, little-endian.
  EXPECT_EQ(f.data[2], 0xC0);
  EXPECT_EQ(f.data[3], 0x1D);
  EXPECT_EQ(f.data[4], 0xFE);
  EXPECT_EQ(f.data[5], 0xFF);
  const auto v = UnpackPdo(f, map);
  ASSERT_TRUE(v);
  EXPECT_EQ(SignExtend((*v)[1], 32), target);
  CanFrame shorter = f;
  shorter.dlc = 5;
  EXPECT_FALSE(UnpackPdo(shorter, map));
}

TEST(Pdo, MappingWrittenBySdoDrivesTheDictionaryPacking) {
  // The drive stores the mapping the master wrote to 0x1A00 and packs its objects.
  PdoMapping map{{{cia402::kStatusword, 0, 16},
                  {cia402::kVelocityActual, 0, 32},
                  {cia402::kCurrentActual, 0, 16}}};
  ObjectDictionary od;
  od.Add(0x1A00, 0, 1, 0);
  for (uint8_t i = 1; i <= 8; ++i) od.Add(0x1A00, i, 4, 0);
  for (size_t i = 0; i < map.entries.size(); ++i) {
    ASSERT_EQ(od.Write(0x1A00, static_cast<uint8_t>(i + 1), map.entries[i].Encoded(), 4), 0u);
  }
  ASSERT_EQ(od.Write(0x1A00, 0, 3, 1), 0u);
  EXPECT_EQ(od.Get(0x1A00, 1), 0x60410010u);
  EXPECT_EQ(od.Get(0x1A00, 2), 0x606C0020u);
  PdoMapping stored;
  for (uint8_t i = 1; i <= od.Get(0x1A00, 0); ++i) {
    stored.entries.push_back(PdoEntry::Decode(od.Get(0x1A00, i)));
  }
  od.Add(cia402::kStatusword, 0, 2, 0x0637, Access::kReadOnly);
  od.Add(cia402::kVelocityActual, 0, 4, static_cast<uint32_t>(-2000));
  od.Add(cia402::kCurrentActual, 0, 2, static_cast<uint16_t>(-15));
  const CanFrame f = PackPdoFromDictionary(0x183, stored, od);
  ASSERT_EQ(f.dlc, 8);
  const auto v = UnpackPdo(f, map);
  ASSERT_TRUE(v);
  EXPECT_EQ((*v)[0], 0x0637u);
  EXPECT_EQ(SignExtend((*v)[1], 32), -2000);
  EXPECT_EQ(SignExtend((*v)[2], 16), -15);
}

TEST(Pdo, MoreThanSixtyFourBitsIsInvalid) {
  PdoMapping map{{{0x6064, 0, 32}, {0x606C, 0, 32}, {0x6041, 0, 16}}};
  EXPECT_FALSE(map.Valid());
  PdoMapping odd{{{0x6041, 0, 12}}};
  EXPECT_FALSE(odd.Valid());
}

}  // namespace
}  // namespace occ::canopen
