// Frame-level tests of the CANopen codec: exact bytes on the wire (CiA 301).
#include "canopen/codec.h"

#include <gtest/gtest.h>

#include "canopen/bus_load.h"
#include "canopen/frame.h"

namespace occ::canopen {
namespace {

TEST(Nmt, StartNodeIsTwoBytesOnIdZero) {
  const CanFrame f = MakeNmt(NmtCommand::kStart, 5);
  EXPECT_EQ(f.id, 0x000u);
  ASSERT_EQ(f.dlc, 2);
  EXPECT_EQ(f.data[0], 0x01);
  EXPECT_EQ(f.data[1], 5);
  const auto m = ParseNmt(f);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->command, NmtCommand::kStart);
  EXPECT_EQ(m->node, 5);
}

TEST(Nmt, ResetCommunicationToAllAndUnknownCommandRejected) {
  const CanFrame f = MakeNmt(NmtCommand::kResetCommunication, 0);
  EXPECT_EQ(f.data[0], 0x82);
  EXPECT_EQ(f.data[1], 0);
  CanFrame bad = f;
  bad.data[0] = 0x03;
  EXPECT_FALSE(ParseNmt(bad));
  bad = f;
  bad.dlc = 1;
  EXPECT_FALSE(ParseNmt(bad));
}

TEST(Sync, IsIdEightyWithoutData) {
  const CanFrame f = MakeSync();
  EXPECT_EQ(f.id, 0x080u);
  EXPECT_EQ(f.dlc, 0);
  EXPECT_TRUE(IsSync(f));
  CanFrame emcy = f;
  emcy.id = 0x081;
  EXPECT_FALSE(IsSync(emcy));
}

TEST(Heartbeat, CarriesNmtStateOnSevenHundredPlusNode) {
  const CanFrame f = MakeHeartbeat(3, NmtState::kOperational);
  EXPECT_EQ(f.id, 0x703u);
  ASSERT_EQ(f.dlc, 1);
  EXPECT_EQ(f.data[0], 0x05);
  const auto h = ParseHeartbeat(f);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->node, 3);
  EXPECT_EQ(h->state, NmtState::kOperational);
  const auto boot = ParseHeartbeat(MakeHeartbeat(3, NmtState::kBootUp));
  ASSERT_TRUE(boot);
  EXPECT_EQ(boot->state, NmtState::kBootUp);
  CanFrame junk = f;
  junk.data[0] = 0x33;
  EXPECT_FALSE(ParseHeartbeat(junk));
}

TEST(Emcy, ErrorCodeLittleEndianThenRegister) {
  Emcy e;
  e.node = 2;
  e.error_code = emcy::kHeartbeatError;
  e.error_register = 0x11;
  e.manufacturer = {1, 2, 3, 4, 5};
  const CanFrame f = MakeEmcy(e);
  EXPECT_EQ(f.id, 0x082u);
  ASSERT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data[0], 0x30);
  EXPECT_EQ(f.data[1], 0x81);
  EXPECT_EQ(f.data[2], 0x11);
  EXPECT_EQ(f.data[7], 5);
  const auto p = ParseEmcy(f);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->node, 2);
  EXPECT_EQ(p->error_code, 0x8130);
  EXPECT_EQ(p->error_register, 0x11);
  EXPECT_FALSE(ParseEmcy(MakeSync()));  // SYNC shares function code 0x080 with node 0
}

TEST(Sdo, ExpeditedDownloadRequestBytes) {
  Sdo s;
  s.kind = SdoKind::kDownloadRequest;
  s.index = 0x6060;
  s.subindex = 0;
  s.value = 9;
  s.size = 1;
  const CanFrame f = MakeSdo(4, s);
  EXPECT_EQ(f.id, 0x604u);
  ASSERT_EQ(f.dlc, 8);
  // ccs=1, n=3 unused bytes, e=1, s=1 -> 0x2F (CiA 301 §7.2.4.3.3).
  EXPECT_EQ(f.data[0], 0x2F);
  EXPECT_EQ(f.data[1], 0x60);
  EXPECT_EQ(f.data[2], 0x60);
  EXPECT_EQ(f.data[3], 0x00);
  EXPECT_EQ(f.data[4], 9);
  const auto p = ParseSdo(f);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->kind, SdoKind::kDownloadRequest);
  EXPECT_EQ(p->size, 1);
  EXPECT_EQ(p->value, 9u);
}

TEST(Sdo, FourByteDownloadIsTwentyThreeAndResponseSixty) {
  Sdo s;
  s.kind = SdoKind::kDownloadRequest;
  s.index = 0x1016;
  s.subindex = 1;
  s.value = 0x007F0028;
  s.size = 4;
  const CanFrame f = MakeSdo(1, s);
  EXPECT_EQ(f.data[0], 0x23);
  EXPECT_EQ(f.data[4], 0x28);
  EXPECT_EQ(f.data[6], 0x7F);
  Sdo r;
  r.kind = SdoKind::kDownloadResponse;
  r.index = 0x1016;
  r.subindex = 1;
  const CanFrame rf = MakeSdo(1, r);
  EXPECT_EQ(rf.id, 0x581u);
  EXPECT_EQ(rf.data[0], 0x60);
  const auto p = ParseSdo(rf);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->kind, SdoKind::kDownloadResponse);
  EXPECT_EQ(p->index, 0x1016);
  EXPECT_EQ(p->subindex, 1);
}

TEST(Sdo, UploadRequestAndTwoByteResponse) {
  Sdo q;
  q.kind = SdoKind::kUploadRequest;
  q.index = 0x6041;
  const CanFrame qf = MakeSdo(7, q);
  EXPECT_EQ(qf.id, 0x607u);
  EXPECT_EQ(qf.data[0], 0x40);
  Sdo r;
  r.kind = SdoKind::kUploadResponse;
  r.index = 0x6041;
  r.value = 0x0637;
  r.size = 2;
  const CanFrame rf = MakeSdo(7, r);
  EXPECT_EQ(rf.id, 0x587u);
  EXPECT_EQ(rf.data[0], 0x4B);  // scs=2, n=2, e=1, s=1
  EXPECT_EQ(rf.data[4], 0x37);
  EXPECT_EQ(rf.data[5], 0x06);
  const auto p = ParseSdo(rf);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->kind, SdoKind::kUploadResponse);
  EXPECT_EQ(p->size, 2);
  EXPECT_EQ(p->value, 0x0637u);
}

TEST(Sdo, AbortCarriesCodeLittleEndian) {
  Sdo a;
  a.kind = SdoKind::kAbort;
  a.index = 0x6060;
  a.value = sdo_abort::kValueRange;
  const CanFrame f = MakeSdo(2, a);
  EXPECT_EQ(f.id, 0x582u);
  EXPECT_EQ(f.data[0], 0x80);
  EXPECT_EQ(f.data[4], 0x30);
  EXPECT_EQ(f.data[5], 0x00);
  EXPECT_EQ(f.data[6], 0x09);
  EXPECT_EQ(f.data[7], 0x06);
  const auto p = ParseSdo(f);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->kind, SdoKind::kAbort);
  EXPECT_EQ(p->value, sdo_abort::kValueRange);
}

TEST(Sdo, SegmentedTransferIsNotPartOfTheSubset) {
  CanFrame f;
  f.id = 0x601;
  f.dlc = 8;
  f.data[0] = 0x21;  // segmented download initiate (e = 0)
  EXPECT_FALSE(ParseSdo(f));
}

TEST(FrameBits, EightByteFrameIs111NominalAnd135Worst) {
  EXPECT_EQ(FrameBitsNominal(8), 111);
  EXPECT_EQ(FrameBitsWorstCase(8), 135);
  EXPECT_EQ(FrameBitsNominal(0), 47);
}

TEST(BusLoad, DesignFigureForSyncPlusEightFullPdosAt500Hz) {
  // docs/DESIGN.md §5: SYNC + 4 RPDO + 4 TPDO of 8 bytes at 500 Hz = 47 % (57 % worst).
  const std::vector<CyclicFrame> frames = {{"SYNC", 0, 500.0}, {"PDO", 8, 8 * 500.0}};
  const BusLoad l = ComputeBusLoad(frames, 1e6);
  EXPECT_NEAR(l.nominal_percent, 46.75, 0.01);
  EXPECT_NEAR(l.worst_percent, 56.75, 0.01);
  const BusLoad k = ComputeBusLoad({{"SYNC", 0, 1000.0}, {"PDO", 8, 8000.0}}, 1e6);
  EXPECT_NEAR(k.nominal_percent, 93.5, 0.01);
  EXPECT_NEAR(k.worst_percent, 113.5, 0.01);
}

}  // namespace
}  // namespace occ::canopen
