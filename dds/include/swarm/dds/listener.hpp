#pragma once
// Taking samples where they arrive. A DataListener runs one callback in the thread that put a
// sample into one of its readers: Cyclone's receive thread, which delivers a sample of an in-sync
// writer synchronously (Internal/SynchronousDeliveryPriorityThreshold 0, the default). No
// application thread is woken in between, which is what ddsperf's "listener" mode does and what a
// WaitSet cannot: a wait set's thread is woken by the receive thread, one futex hand-off each way
// of a round trip (docs/ARCHITECTURE.md, "The critical path").
//
// The callback may be called from several of Cyclone's threads (receive threads, delivery queues)
// and concurrently with the owner's own thread: the owner serialises with a mutex of its own. It
// may take from any reader and write to any writer; it must not block for long (while it runs,
// that receive thread delivers nothing else, acknowledgements included).
#include <dds/dds.h>

#include <functional>
#include <vector>

#include "swarm/dds/entity.hpp"

namespace swarm::dds {

class DataListener {
 public:
  // on_data(reader): data (or an instance state change) is available on `reader`.
  explicit DataListener(std::function<void(dds_entity_t reader)> on_data);
  DataListener(const DataListener&) = delete;
  DataListener& operator=(const DataListener&) = delete;
  ~DataListener();

  // A sample already in the reader raises no callback until the next one arrives: take it
  // after attaching.
  template <typename M, typename T>
  void attach(Reader<M, T>& r) {
    attach_reader(r.get());
  }
  // Stops the callbacks: returns once none runs, and none runs afterwards. The owner calls it
  // before its readers go, and never while holding a lock the callback takes (Cyclone waits for a
  // running callback to return). Idempotent; the destructor calls it.
  void detach();
  // Readers attached and not yet detached.
  std::size_t attached() const { return readers_.size(); }

 private:
  static void on_data_available(dds_entity_t reader, void* arg);
  void attach_reader(dds_entity_t reader);
  std::function<void(dds_entity_t)> on_data_;
  dds_listener_t* listener_ = nullptr;
  std::vector<dds_entity_t> readers_;
};

}  // namespace swarm::dds
