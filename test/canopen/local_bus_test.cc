// LocalBus: the two-process CAN bus of the graph tests, exercised in one process (the two
// sides are two sockets; nothing here depends on them living in one process).
#include "canopen/local_bus.h"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <system_error>

#include "canopen/can_socket.h"

namespace occ::canopen {
namespace {

// A bus name of its own per test, so that parallel test processes never meet.
std::string BusName(const char* test) { return std::string(test) + "-" + std::to_string(getpid()); }

CanFrame Frame(uint32_t id, uint8_t first, bool extended = false) {
  CanFrame f;
  f.id = id;
  f.dlc = 2;
  f.data[0] = first;
  f.data[1] = 0xA5;
  f.extended = extended;
  return f;
}

TEST(LocalBus, InterfaceNamesSelectIt) {
  std::string bus;
  EXPECT_TRUE(IsLocalBus("local:robot", &bus));
  EXPECT_EQ(bus, "robot");
  EXPECT_FALSE(IsLocalBus("can0"));
  EXPECT_FALSE(IsLocalBus("vcan0"));
  EXPECT_FALSE(IsHardwareInterface("local:robot"));
  EXPECT_FALSE(IsHardwareInterface("occnosuchcan0"));
  EXPECT_FALSE(IsHardwareInterface("lo"));  // a virtual device
}

// An interface is hardware when sysfs gives it a device (can0 on a USB adapter), virtual
// otherwise (vcan0): a fake sysfs tree of both.
TEST(CanInterface, HardwareIsTheOneWithADevice) {
  char dir[] = "/tmp/occ-sysfs-XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  const std::string root = dir;
  ASSERT_EQ(::mkdir((root + "/can0").c_str(), 0755), 0);
  ASSERT_EQ(::mkdir((root + "/can0/device").c_str(), 0755), 0);
  ASSERT_EQ(::mkdir((root + "/vcan0").c_str(), 0755), 0);
  EXPECT_TRUE(IsHardwareInterface("can0", root));
  EXPECT_FALSE(IsHardwareInterface("vcan0", root));
  EXPECT_FALSE(IsHardwareInterface("can1", root));
  EXPECT_FALSE(IsHardwareInterface("../" + root.substr(root.rfind('/') + 1) + "/can0", root));
  ::rmdir((root + "/can0/device").c_str());
  ::rmdir((root + "/can0").c_str());
  ::rmdir((root + "/vcan0").c_str());
  ::rmdir(dir);
}

TEST(LocalBus, FramesCrossBothWaysInOrderWithTheirFlags) {
  const std::string name = BusName("order");
  LocalBus master(name, LocalBusRole::kMaster);
  LocalBus devices(name, LocalBusRole::kDevices);
  for (uint8_t k = 0; k < 200; ++k)
    ASSERT_EQ(master.Send(Frame(0x200 + k % 4, k)), SendResult::kOk);
  for (uint8_t k = 0; k < 200; ++k) {
    const auto f = devices.Receive();
    ASSERT_TRUE(f) << "frame " << int(k);
    EXPECT_EQ(f->id, 0x200u + k % 4);
    EXPECT_EQ(f->data[0], k);
    EXPECT_EQ(f->data[1], 0xA5);
    EXPECT_FALSE(f->extended);
  }
  EXPECT_FALSE(devices.Receive());
  ASSERT_EQ(devices.Send(Frame(0x181, 7, /*extended=*/true)), SendResult::kOk);
  const auto back = master.Receive();
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->extended);
  EXPECT_EQ(back->id, 0x181u);
}

TEST(LocalBus, SendWithoutTheOtherSideFailsAndASecondMasterIsRefused) {
  const std::string name = BusName("alone");
  LocalBus master(name, LocalBusRole::kMaster);
  EXPECT_EQ(master.Send(Frame(0x80, 0)), SendResult::kError);
  try {
    LocalBus second(name, LocalBusRole::kMaster);
    FAIL() << "two masters on one local bus";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("another process holds this side"), std::string::npos)
        << e.what();
  }
}

// A side that restarts (the bridge respawned by the launcher) is reached again.
TEST(LocalBus, ARestartedSideIsReachedAgain) {
  const std::string name = BusName("restart");
  LocalBus devices(name, LocalBusRole::kDevices);
  auto master = std::make_unique<LocalBus>(name, LocalBusRole::kMaster);
  ASSERT_EQ(devices.Send(Frame(0x701, 5)), SendResult::kOk);
  ASSERT_TRUE(master->Receive());
  master.reset();
  EXPECT_EQ(devices.Send(Frame(0x701, 5)), SendResult::kError);
  master = std::make_unique<LocalBus>(name, LocalBusRole::kMaster);
  ASSERT_EQ(devices.Send(Frame(0x701, 6)), SendResult::kOk);
  const auto f = master->Receive();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->data[0], 6);
  ASSERT_EQ(master->Send(Frame(0x000, 1)), SendResult::kOk);
  EXPECT_TRUE(devices.Receive());
}

// Anyone in the namespace can address the master's socket: only the devices side counts.
TEST(LocalBus, FramesFromAnyOtherSenderAreDroppedAndCounted) {
  const std::string name = BusName("foreign");
  LocalBus master(name, LocalBusRole::kMaster);
  LocalBus devices(name, LocalBusRole::kDevices);
  const int intruder = ::socket(AF_UNIX, SOCK_DGRAM, 0);
  ASSERT_GE(intruder, 0);
  sockaddr_un to{};
  to.sun_family = AF_UNIX;
  const std::string path = "occ-can/" + name + "/master";
  std::memcpy(to.sun_path + 1, path.data(), path.size());
  const char junk[16] = {0x01, 0x07};
  ASSERT_EQ(::sendto(intruder, junk, sizeof junk, 0, reinterpret_cast<sockaddr*>(&to),
                     static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + path.size())),
            16);
  ::close(intruder);
  ASSERT_EQ(devices.Send(Frame(0x702, 9)), SendResult::kOk);
  const auto f = master.Receive();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->id, 0x702u);
  EXPECT_EQ(master.foreign_frames(), 1);
}

}  // namespace
}  // namespace occ::canopen
