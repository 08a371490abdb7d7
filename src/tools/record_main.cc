// occ_record: records the LCM channels matching a regular expression into an LCM log
// (the lcm-logger file format, read by lcm::LogFile, lcm-logplayer and tools/occlog.py),
// with a subscription queue deep enough that a busy machine does not make it drop
// messages.
//
// Why not only lcm-logger: LCM's receive thread queues each message for the subscriptions
// that match it and drops it when every one of their queues is full; lcm-logger's one
// subscription keeps the default capacity (30 messages, three ticks of a lockstep run), so
// a logger descheduled for a few milliseconds loses messages. The launcher records every
// channel with lcm-logger (run.lcmlog) and the channels ./occ replay compares with this
// recorder (control.lcmlog), whose queue holds many seconds of them.
//
// Exit: 0 after SIGINT/SIGTERM with everything written; 1 when the log cannot be written
// or LCM fails; 2 on bad arguments.
#include <lcm/lcm.h>
#include <poll.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "common/node.h"

namespace {

struct Recorder {
  lcm_eventlog_t* log = nullptr;
  int64_t events = 0;
  int64_t bytes = 0;
  bool write_failed = false;
};

void OnMessage(const lcm_recv_buf_t* rbuf, const char* channel, void* user) {
  Recorder* r = static_cast<Recorder*>(user);
  if (r->write_failed) return;
  lcm_eventlog_event_t e{};
  e.eventnum = r->events;
  e.timestamp = rbuf->recv_utime;
  e.channellen = static_cast<int32_t>(std::strlen(channel));
  e.datalen = static_cast<int32_t>(rbuf->data_size);
  e.channel = const_cast<char*>(channel);
  e.data = rbuf->data;
  if (lcm_eventlog_write_event(r->log, &e) != 0) {
    r->write_failed = true;
    return;
  }
  ++r->events;
  r->bytes += e.datalen;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "OCC recorder: the LCM channels matching a regular expression into an LCM log (the "
      "lcm-logger format), with a deep subscription queue so that a busy machine loses "
      "nothing"};
  std::string lcm_url, channels = ".*", out;
  int queue = 1000000;
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or loopback)");
  app.add_option("--channel", channels, "channels to record (POSIX regular expression, whole name)")
      ->capture_default_str();
  app.add_option("--queue", queue,
                 "messages the subscription may hold before LCM drops any (memory: about "
                 "their size each)")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  app.add_option("log", out, "log file to write (replaced if present)")->required();
  CLI11_PARSE(app, argc, argv);

  const std::string url = occ::ResolveLcmUrl(lcm_url);
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    spdlog::error("occ_record: cannot open LCM at {}", url);
    return 1;
  }
  Recorder r;
  r.log = lcm_eventlog_create(out.c_str(), "w");
  if (r.log == nullptr) {
    spdlog::error("occ_record: cannot write {}: {}", out, std::strerror(errno));
    return 1;
  }
  lcm_subscription_t* sub = lcm_subscribe(lcm.getUnderlyingLCM(), channels.c_str(), &OnMessage, &r);
  if (sub == nullptr || lcm_subscription_set_queue_capacity(sub, queue) != 0) {
    spdlog::error("occ_record: cannot subscribe to {} with a queue of {}", channels, queue);
    lcm_eventlog_destroy(r.log);
    return 1;
  }
  std::atomic<bool>& stop = occ::InstallStopSignals();
  spdlog::info("occ_record: recording {} from {} to {} (queue {})", channels, url, out, queue);
  int rc = 0;
  while (!stop.load() && !r.write_failed) {
    pollfd pfd{lcm.getFileno(), POLLIN, 0};
    const int ready = poll(&pfd, 1, 100);
    if (ready > 0 && lcm.handle() != 0) {
      spdlog::error("occ_record: LCM failed");
      rc = 1;
      break;
    }
  }
  // Whatever the receive thread queued before the stop signal is written too.
  while (!r.write_failed && lcm.handleTimeout(0) > 0) {
  }
  if (r.write_failed) {
    spdlog::error("occ_record: writing {} failed after {} events: {}", out, r.events,
                  std::strerror(errno));
    rc = 1;
  }
  lcm_unsubscribe(lcm.getUnderlyingLCM(), sub);
  lcm_eventlog_destroy(r.log);  // flushes and closes
  spdlog::info("occ_record: {} events, {} bytes of messages in {}", r.events, r.bytes, out);
  return rc;
}
