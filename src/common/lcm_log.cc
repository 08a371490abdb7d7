#include "common/lcm_log.h"

#include <sys/stat.h>

#include <cstdint>
#include <cstdio>

namespace occ {
namespace {

// Sync word, event number, timestamp, channel length, data length (lcm eventlog format).
constexpr int64_t kEventHeaderBytes = 4 + 8 + 8 + 4 + 4;

// Length of the intact event at `offset` (sync word, sane lengths, inside the file), or 0.
int64_t IntactEventBytes(FILE* f, int64_t offset) {
  unsigned char h[kEventHeaderBytes];
  if (fseeko(f, offset, SEEK_SET) != 0 || fread(h, 1, sizeof h, f) != sizeof h) return 0;
  auto be32 = [&](int at) {
    return (uint32_t{h[at]} << 24) | (uint32_t{h[at + 1]} << 16) | (uint32_t{h[at + 2]} << 8) |
           uint32_t{h[at + 3]};
  };
  const uint32_t magic = be32(0);
  const int32_t channel = static_cast<int32_t>(be32(20)), data = static_cast<int32_t>(be32(24));
  if (magic != 0xEDA1DA01u || channel <= 0 || channel >= 1000 || data < 0) return 0;
  const int64_t bytes = kEventHeaderBytes + int64_t{channel} + data;
  if (fseeko(f, 0, SEEK_END) != 0 || ftello(f) < offset + bytes) return 0;
  return bytes;
}

}  // namespace

LogError::LogError(const std::string& file, int64_t offset, const std::string& what)
    : std::runtime_error(file + (offset >= 0 ? ": byte offset " + std::to_string(offset) : "") +
                         ": " + what),
      file_(file),
      offset_(offset) {}

LogReader::LogReader(const std::string& path, OnDamage on_damage)
    : path_(path), on_damage_(on_damage) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    throw LogError(path, -1, "cannot open log (no such file)");
  }
  size_ = st.st_size;
  log_ = std::make_unique<lcm::LogFile>(path, "r");
  if (!log_->good()) throw LogError(path, -1, "cannot open log");
}

LogReader::~LogReader() = default;

const lcm::LogEvent* LogReader::Next() {
  FILE* f = log_->getFilePtr();
  const int64_t before = ftello(f);
  event_ = log_->readNextEvent();
  if (event_ == nullptr) {
    if (before < size_) {
      // lcm::LogFile also refuses an intact event whose successor has a bad header: find
      // where the damage really starts.
      const int64_t damage = before + IntactEventBytes(f, before);
      return Damaged(LogError(path_, damage,
                              "truncated or corrupt event (" + std::to_string(size_ - damage) +
                                  " bytes to the end of the file do not form an event)"));
    }
    return nullptr;
  }
  const int64_t after = ftello(f);
  offset_ = after - kEventHeaderBytes - event_->channel.size() - event_->datalen;
  if (offset_ != before) {
    return Damaged(LogError(path_, before,
                            "corrupt: " + std::to_string(offset_ - before) +
                                " bytes before the next sync word (event on " + event_->channel +
                                " at " + std::to_string(offset_) + ")"));
  }
  return event_;
}

const lcm::LogEvent* LogReader::Damaged(const LogError& error) {
  if (on_damage_ == OnDamage::kThrow) throw error;
  damage_ = error.what();
  event_ = nullptr;
  return nullptr;
}

void LogReader::ThrowUndecodable(const char* type) const {
  const std::string channel = event_ != nullptr ? event_->channel : "?";
  throw LogError(
      path_, offset_,
      "channel " + channel + " does not decode as " + type + " (type mismatch or corrupt payload)");
}

LogWriter::LogWriter(const std::string& path) : path_(path) {
  log_ = std::make_unique<lcm::LogFile>(path, "w");
  if (!log_->good()) throw LogError(path, -1, "cannot create log");
}

LogWriter::~LogWriter() = default;

void LogWriter::WriteRaw(const std::string& channel, int64_t timestamp_us) {
  lcm::LogEvent event{};
  event.timestamp = timestamp_us;
  event.channel = channel;
  event.datalen = static_cast<int32_t>(buffer_.size());
  event.data = buffer_.data();
  if (log_->writeEvent(&event) != 0) {
    throw LogError(path_, -1, "cannot write (disk full?)");
  }
}

}  // namespace occ
