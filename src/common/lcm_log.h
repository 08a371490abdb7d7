// Reading recorded runs (LCM logs, lcm::LogFile) with the byte offset of every event, so
// that damage is reported where it is: a truncated last event, garbage that the reader
// had to skip to find the next sync word, or a message that does not decode as the type
// its channel carries (docs/DESIGN.md §3).
#pragma once

#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace occ {

// A damaged or unreadable log; what() names the file and the byte offset.
class LogError : public std::runtime_error {
 public:
  LogError(const std::string& file, int64_t offset, const std::string& what);
  const std::string& file() const { return file_; }
  int64_t offset() const { return offset_; }  // -1: the file as a whole (cannot open)

 private:
  std::string file_;
  int64_t offset_;
};

class LogReader {
 public:
  // What damage (a truncated event, garbage before a sync word) does: throw LogError, or
  // end the log there like its end of file, with damage() saying where.
  enum class OnDamage { kThrow, kEnd };
  // Throws LogError if the file cannot be opened.
  explicit LogReader(const std::string& path, OnDamage on_damage = OnDamage::kThrow);
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  // The next event, or nullptr at the end of the file (or at the first damage with
  // OnDamage::kEnd). Events before the damage have been returned; after a throw the reader
  // is unusable.
  const lcm::LogEvent* Next();
  // Empty, or the damage that ended the log (file, byte offset, what), with OnDamage::kEnd.
  const std::string& damage() const { return damage_; }

  // Decodes the last event as Msg; throws LogError (type mismatch or corrupt payload)
  // naming channel, offset and type.
  template <class Msg>
  Msg Decode() const {
    Msg m;
    if (event_ == nullptr || m.decode(event_->data, 0, event_->datalen) != event_->datalen) {
      ThrowUndecodable(Msg::getTypeName());
    }
    return m;
  }

 private:
  [[noreturn]] void ThrowUndecodable(const char* type) const;

  const lcm::LogEvent* Damaged(const LogError& error);

  std::string path_;
  OnDamage on_damage_;
  std::string damage_;
  std::unique_ptr<lcm::LogFile> log_;
  const lcm::LogEvent* event_ = nullptr;
  int64_t offset_ = 0, size_ = 0;
};

// Writes typed messages to a new LCM log (tests, generated benchmark logs).
class LogWriter {
 public:
  // Throws LogError if the file cannot be created.
  explicit LogWriter(const std::string& path);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  template <class Msg>
  void Write(const std::string& channel, int64_t timestamp_us, const Msg& msg) {
    buffer_.resize(msg.getEncodedSize());
    msg.encode(buffer_.data(), 0, static_cast<int>(buffer_.size()));
    WriteRaw(channel, timestamp_us);
  }

 private:
  void WriteRaw(const std::string& channel, int64_t timestamp_us);

  std::string path_;
  std::unique_ptr<lcm::LogFile> log_;
  std::vector<uint8_t> buffer_;
};

}  // namespace occ
