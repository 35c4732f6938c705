#include "sim/verdict.hpp"

#include <cmath>
#include <sstream>

#include "core/rotation.hpp"

namespace zerog {

std::string FidelityVerdict::Summary() const {
  if (reasons.empty()) return std::string();
  std::string s = reasons.front().text;
  if (reasons.size() > 1) s += " (and " + std::to_string(reasons.size() - 1) + " more)";
  return s;
}

std::optional<double> FidelityMonitor::Window::pos_rms() const {
  if (n == 0) return std::nullopt;
  return std::sqrt(pos_sq / static_cast<double>(n));
}
std::optional<double> FidelityMonitor::Window::att_rms_deg() const {
  if (n == 0) return std::nullopt;
  return RadToDeg(std::sqrt(att_sq / static_cast<double>(n)));
}

void FidelityMonitor::Check(double t_s, bool now, std::optional<double>& first, const char* what,
                            double value, double limit, const char* unit, const EventSink& event) {
  if (!now || first) return;
  first = t_s;
  event(FidelityEvent{t_s, what, value, limit, unit, std::string()});
}

void FidelityMonitor::TrackWindow(Window& w, const char* name, double t_s, double dt_s,
                                  double pos_err_m, double att_err_rad, const EventSink& event) {
  if (w.first_s < 0.0) w.first_s = t_s;
  w.pos_sq += pos_err_m * pos_err_m;
  w.att_sq += att_err_rad * att_err_rad;
  ++w.n;
  // The running RMS, once a quarter second of the window is in (one sample is not a figure).
  if (static_cast<double>(w.n) * dt_s < 0.25) return;
  // The names are made only when an event is due: no allocation in the step otherwise.
  if (!w.pos_exceeded_s && *w.pos_rms() > spec_.max_tracking_pos_err_m) {
    const std::string what = std::string(name) + "_pos_err_rms_m";
    Check(t_s, true, w.pos_exceeded_s, what.c_str(), *w.pos_rms(), spec_.max_tracking_pos_err_m,
          "m", event);
  }
  if (!w.att_exceeded_s && *w.att_rms_deg() > spec_.max_tracking_att_err_deg) {
    const std::string what = std::string(name) + "_att_err_rms_deg";
    Check(t_s, true, w.att_exceeded_s, what.c_str(), *w.att_rms_deg(),
          spec_.max_tracking_att_err_deg, "deg", event);
  }
}

void FidelityMonitor::Sample(double t_s, double dt_s, double window_from_s, double pos_err_m,
                             double att_err_rad, bool after_first_contact, double energy_injected_J,
                             bool rotors_saturated, const EventSink& event) {
  last_t_s_ = t_s;
  if (after_first_contact) {
    TrackWindow(contact_, "contact_tracking", t_s, dt_s, pos_err_m, att_err_rad, event);
  } else if (t_s >= window_from_s - 0.5 * dt_s) {
    TrackWindow(pre_, "pre_contact_tracking", t_s, dt_s, pos_err_m, att_err_rad, event);
  }
  energy_injected_J_ = energy_injected_J;
  Check(t_s, energy_injected_J > spec_.max_energy_injected_J, energy_exceeded_s_,
        "energy_injected_J", energy_injected_J, spec_.max_energy_injected_J, "J", event);
  if (rotors_saturated) saturation_s_ += dt_s;
  Check(t_s, saturation_s_ > spec_.max_saturation_s, saturation_exceeded_s_, "saturation_s",
        saturation_s_, spec_.max_saturation_s, "s", event);
}

FidelityVerdict FidelityMonitor::Verdict(const std::vector<FidelityReason>& extra) const {
  FidelityVerdict v;
  auto add = [&](const char* what, double value, double limit, const char* unit,
                 std::optional<double> since, const std::string& text) {
    v.reasons.push_back({what, value, limit, unit, since.value_or(last_t_s_), text});
  };
  if (energy_injected_J_ > spec_.max_energy_injected_J) {
    add("energy_injected_J", energy_injected_J_, spec_.max_energy_injected_J, "J",
        energy_exceeded_s_,
        "the emulator injected " +
            FormatExceeds(energy_injected_J_, spec_.max_energy_injected_J, "J"));
  }
  auto window = [&](const Window& w, const char* name, const char* phrase) {
    if (auto p = w.pos_rms(); p && *p > spec_.max_tracking_pos_err_m) {
      add((std::string(name) + "_pos_err_rms_m").c_str(), *p, spec_.max_tracking_pos_err_m, "m",
          w.pos_exceeded_s,
          std::string("cage off the virtual body ") + phrase + " by " +
              FormatExceeds(*p, spec_.max_tracking_pos_err_m, "m") + " RMS");
    }
    if (auto a = w.att_rms_deg(); a && *a > spec_.max_tracking_att_err_deg) {
      add((std::string(name) + "_att_err_rms_deg").c_str(), *a, spec_.max_tracking_att_err_deg,
          "deg", w.att_exceeded_s,
          std::string("cage attitude off the virtual body ") + phrase + " by " +
              FormatExceeds(*a, spec_.max_tracking_att_err_deg, "deg") + " RMS");
    }
  };
  window(pre_, "pre_contact_tracking", "before contact");
  window(contact_, "contact_tracking", "through contact");
  if (saturation_s_ > spec_.max_saturation_s) {
    add("saturation_s", saturation_s_, spec_.max_saturation_s, "s", saturation_exceeded_s_,
        "rotors saturated for " + FormatExceeds(saturation_s_, spec_.max_saturation_s, "s"));
  }
  for (const FidelityReason& r : extra) v.reasons.push_back(r);
  v.faithful = v.reasons.empty();
  return v;
}

FidelityFigures FidelityMonitor::Figures() const {
  return {energy_injected_J_, pre_.pos_rms(),         pre_.att_rms_deg(),
          contact_.pos_rms(), contact_.att_rms_deg(), saturation_s_};
}

}  // namespace zerog
