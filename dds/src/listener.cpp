#include "swarm/dds/listener.hpp"

#include <utility>

namespace swarm::dds {

DataListener::DataListener(std::function<void(dds_entity_t)> on_data)
    : on_data_(std::move(on_data)), listener_(dds_create_listener(this)) {
  dds_lset_data_available(listener_, &DataListener::on_data_available);
}

DataListener::~DataListener() {
  detach();
  dds_delete_listener(listener_);
}

void DataListener::Lock::lock() {
  l_.mu_.lock();
  l_.holder_ = std::this_thread::get_id();
}

void DataListener::Lock::unlock() {
  l_.run_noted();
  l_.holder_ = std::thread::id{};
  l_.mu_.unlock();
  // A reader noted after run_noted, by a thread whose try_lock failed while this one held mu_.
  l_.run_if_free();
}

bool DataListener::noted_empty() {
  std::lock_guard<std::mutex> n(noted_mu_);
  return noted_.empty();
}

void DataListener::run_noted() {
  for (;;) {
    std::vector<dds_entity_t> batch;
    {
      std::lock_guard<std::mutex> n(noted_mu_);
      batch.swap(noted_);
    }
    if (batch.empty()) return;
    // One callback per reader, in the order the readers were first noted.
    for (std::size_t i = 0; i < batch.size(); ++i) {
      bool dup = false;
      for (std::size_t j = 0; j < i && !dup; ++j) dup = batch[j] == batch[i];
      if (!dup) on_data_(batch[i]);
    }
  }
}

void DataListener::run_if_free() {
  // Every thread that notes a reader then tries the lock; one that fails knows the holder looks
  // at the noted readers after it lets go, so nothing noted is left behind.
  while (holder_ != std::this_thread::get_id() && !noted_empty()) {
    if (!mu_.try_lock()) return;
    holder_ = std::this_thread::get_id();
    run_noted();
    holder_ = std::thread::id{};
    mu_.unlock();
  }
}

void DataListener::on_data_available(dds_entity_t reader, void* arg) {
  auto& self = *static_cast<DataListener*>(arg);
  {
    std::lock_guard<std::mutex> n(self.noted_mu_);
    self.noted_.push_back(reader);
  }
  // Inside a write of the holder (this thread): later, when it lets go. Held by another thread:
  // that thread runs it when it lets go.
  self.run_if_free();
}

void DataListener::attach_reader(dds_entity_t reader) {
  check(dds_set_listener(reader, listener_), "set data listener");
  readers_.push_back(reader);
}

void DataListener::detach() {
  // dds_set_listener returns once a callback running on the reader has returned. A reader
  // deleted already (its owner went first) answers with an error, which is fine here.
  for (const dds_entity_t r : readers_) (void)dds_set_listener(r, nullptr);
  readers_.clear();
}

}  // namespace swarm::dds
