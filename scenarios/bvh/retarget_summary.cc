// RetargetSummaryToJson and DescribeRetargetSummary (retarget.h).
#include <sstream>

#include "core/util/format_fixed.h"
#include "scenarios/bvh/retarget.h"

namespace sfsat {

nlohmann::json RetargetSummaryToJson(const RetargetSummary& s) {
  nlohmann::json hinges = nlohmann::json::array();
  for (const RetargetHingeResidual& h : s.hinges) {
    hinges.push_back({{"role", h.role},
                      {"lower_twist_dropped_rms_deg", h.residual_rms_deg},
                      {"lower_twist_dropped_max_deg", h.residual_max_deg},
                      {"upper_twist_added_rms_deg", h.upper_twist_rms_deg},
                      {"upper_twist_added_max_deg", h.upper_twist_max_deg},
                      {"direction_error_max_deg", h.direction_error_max_deg}});
  }
  return {{"num_frames", s.num_frames},
          {"fps", s.fps},
          {"rest_pose", s.rest_frame < 0 ? nlohmann::json("zero") : nlohmann::json(s.rest_frame)},
          {"units_to_m", s.units_to_m},
          {"root_scale", s.root_scale},
          {"leg_ratio", s.leg_ratio},
          {"facing_correction_deg", s.facing_correction_deg},
          {"ground_offset_m", s.ground_offset_m},
          {"ground_offset_range_m", s.ground_offset_range_m},
          {"ignored_roles", s.ignored_roles},
          {"unmapped_roles", s.unmapped_roles},
          {"hinges", hinges}};
}

std::string DescribeRetargetSummary(const RetargetSummary& s) {
  std::ostringstream out;
  out << "retargeted " << s.num_frames << " frames at " << FormatFixed(s.fps, 1)
      << " fps: rest pose " << (s.rest_frame < 0 ? "zero" : "frame " + std::to_string(s.rest_frame))
      << ", units " << FormatFixed(s.units_to_m, 5) << " m, root scale "
      << FormatFixed(s.root_scale, 5) << ", facing turned "
      << FormatFixed(s.facing_correction_deg, 1) << " deg, ground offset "
      << FormatFixed(s.ground_offset_m, 3) << " m (range "
      << FormatFixed(s.ground_offset_range_m, 3) << ")\n";
  if (!s.unmapped_roles.empty()) {
    out << "  unmapped roles (follow their parent):";
    for (const std::string& r : s.unmapped_roles) out << " " << r;
    out << "\n";
  }
  if (!s.ignored_roles.empty()) {
    out << "  mapped roles the avatar lacks:";
    for (const std::string& r : s.ignored_roles) out << " " << r;
    out << "\n";
  }
  for (const RetargetHingeResidual& h : s.hinges) {
    out << "  " << h.role << ": twist a hinge cannot give, dropped: rms "
        << FormatFixed(h.residual_rms_deg, 1) << " max " << FormatFixed(h.residual_max_deg, 1)
        << " deg; moved into the upper segment: rms " << FormatFixed(h.upper_twist_rms_deg, 1)
        << " max " << FormatFixed(h.upper_twist_max_deg, 1) << " deg";
    if (h.direction_error_max_deg > 0.1) {
      out << "; bone direction off by up to " << FormatFixed(h.direction_error_max_deg, 1)
          << " deg (beyond the hinge's reach)";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace sfsat
