// Reading recorded runs (LCM logs, lcm::LogFile) with the byte offset of every event, so
// that damage is reported where it is: a truncated last event, garbage that the reader
// had to skip to find the next sync word, or a message that does not decode as the type
// its channel carries (DESIGN.md §3).
#pragma once

#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <stdexcept>
#include <string>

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
  // Throws LogError if the file cannot be opened.
  explicit LogReader(const std::string& path);
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  // The next event, or nullptr at the clean end of the file. Throws LogError at the first
  // damage: a truncated event, or bytes skipped before a sync word. Events before the
  // damage have been returned; the reader is unusable after a throw.
  const lcm::LogEvent* Next();
  // Byte offset where the event last returned by Next() starts.
  int64_t offset() const { return offset_; }
  int64_t file_size() const { return size_; }
  const std::string& path() const { return path_; }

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

  std::string path_;
  std::unique_ptr<lcm::LogFile> log_;
  const lcm::LogEvent* event_ = nullptr;
  int64_t offset_ = 0, size_ = 0;
};

}  // namespace occ
