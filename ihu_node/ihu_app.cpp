#include "ihu_node/ihu_app.hpp"

namespace ihu {

IhuApp::IhuApp(Fabric& fabric, const IhuOptions& options)
    : fabric_(fabric), options_(options),
      unit_(options.society, options.robot, options.device, options.wiring) {
  endpoint_ = fabric_.open(unit_.endpoint_spec(), [this](const Message& m) { unit_.on_message(m); });
  unit_.attach(endpoint_.get());
  endpoint_->start();
}

std::string IhuApp::fatal_error() {
  std::string error;
  fabric_.spin_until([&] { error = unit_.fatal_error(); return true; }, std::chrono::milliseconds(0));
  return error;
}

std::string IhuApp::summary() {
  std::string line;
  fabric_.spin_until(
      [&] {
        const IhuCounters& c = unit_.counters();
        line = "ihu " + options_.device + " (index " + std::to_string(unit_.device_index()) +
               ", society " + std::to_string(options_.society) + "): ticks " +
               std::to_string(c.ticks) + ", re-sent " + std::to_string(c.resent) +
               ", dropped foreign " + std::to_string(c.foreign) +
               ", stale " + std::to_string(c.stale) + ", rejected chromosomes " +
               std::to_string(c.rejected);
        return true;
      },
      std::chrono::milliseconds(0));
  return line;
}

}  // namespace ihu
