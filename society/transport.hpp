#pragma once
// How a node reaches the others, whatever carries the messages (Fast DDS, or the in-process
// bus). A node opens one Endpoint per society it talks to, naming the topics it hears and
// says. Deliveries to all receivers of one fabric are serialised: never concurrent, never
// re-entrant, so node logic is single-threaded by construction. Nothing is delivered to an
// endpoint before its start(): open, hand the endpoint to the node, then start.

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "society/messages.hpp"

namespace ihu {

using Receiver = std::function<void(const Message&)>;

struct EndpointSpec {
  std::string name;            // for logs
  uint32_t society = 0;        // partition of the tick-path topics
  std::vector<Topic> hears;
  std::vector<Topic> says;
  // DDS: the tick-path partition is per robot too, so societies of two robots with the same
  // id in one pool never meet (the in-process bus carries one robot and ignores it)
  std::string robot;
  // DDS: the IHU whose output and readiness this endpoint writes, in a partition of their own
  // (so DDS-Security can grant each IHU its own); readers hear every device's. Empty: none.
  std::string device;
};

class Endpoint {
 public:
  virtual ~Endpoint() = default;
  // Begins deliveries (samples that arrived since open() come first, in order).
  virtual void start() = 0;
  // Sends on the message's topic (which must be in `says`). Safe from the receiver.
  virtual void send(const Message& message) = 0;
  // Runs `task` in the receiver's serialised context.
  virtual void post(std::function<void()> task) = 0;
  // Readers currently matched by this endpoint's writer of `topic`.
  virtual int matched_readers(Topic topic) const = 0;
};

class Fabric {
 public:
  virtual ~Fabric() = default;
  virtual std::unique_ptr<Endpoint> open(const EndpointSpec& spec, Receiver receiver) = 0;
  // Lets deliveries happen until `done()` holds or `timeout` passes; returns done().
  // `done` is evaluated in a serialised context after deliveries.
  virtual bool spin_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) = 0;
};

}  // namespace ihu
