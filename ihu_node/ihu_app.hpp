#pragma once
// An ihu_node process: one IhuUnit on one fabric endpoint.

#include <memory>
#include <string>

#include "society/ihu_unit.hpp"
#include "society/transport.hpp"

namespace ihu {

struct IhuOptions {
  std::string robot;
  std::string device;
  uint32_t society = 0;
  Wiring wiring = Wiring::kRelay;
};

class IhuApp {
 public:
  IhuApp(Fabric& fabric, const IhuOptions& options);
  // A fatal problem of the unit (empty while fine); safe from any thread.
  std::string fatal_error();
  // One log line: device, ticks, dropped samples.
  std::string summary();

 private:
  Fabric& fabric_;
  IhuOptions options_;
  IhuUnit unit_;
  std::unique_ptr<Endpoint> endpoint_;
};

}  // namespace ihu
