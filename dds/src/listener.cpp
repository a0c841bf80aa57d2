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

void DataListener::on_data_available(dds_entity_t reader, void* arg) {
  static_cast<DataListener*>(arg)->on_data_(reader);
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
