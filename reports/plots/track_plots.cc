#include "reports/plots/track_plots.h"

#include <cctype>
#include <filesystem>

#include "core/io/text_file.h"

namespace sfsat {
namespace {

namespace fs = std::filesystem;

std::vector<double> Frames(const TrackEvaluation& e) {
  return std::vector<double>(e.frames.begin(), e.frames.end());
}

PlotSeries Series(const std::string& label, const std::vector<double>& x,
                  const std::vector<double>& y, const char* color, bool dashed) {
  PlotSeries s;
  s.label = label;
  s.x = x;
  s.y = y;
  s.color = color;
  s.dashed = dashed;
  return s;
}

// A block name as a file name: letters, digits, '_' and '-' kept, anything else '_'.
std::string FileStem(const std::string& name) {
  std::string out;
  for (char c : name)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') ? c : '_';
  return out.empty() ? std::string("_") : out;
}

constexpr const char* kNote =
    "true: solid black, estimated: dashed red. Angles: angle-axis components (ball joints, "
    "reference world axes) or angle about the hinge axis; torso translation of its pivot.";

}  // namespace

std::vector<PlotPanel> DofPanels(const TrackEvaluation& e, const std::string& block) {
  const std::vector<double> x = Frames(e);
  std::vector<PlotPanel> panels;
  for (const DofSeries& dof : e.dofs) {
    if (!block.empty() && dof.block != block) continue;
    PlotPanel panel;
    panel.title = dof.name + " (" + dof.unit + ")";
    panel.x_label = "frame";
    panel.y_label = dof.unit;
    panel.series.push_back(Series("true", x, dof.truth, kTruthColor, false));
    panel.series.push_back(Series("estimated", x, dof.estimated, kEstimateColor, true));
    panels.push_back(panel);
  }
  return panels;
}

std::vector<PlotPanel> ErrorPanels(const TrackEvaluation& e) {
  const std::vector<double> x = Frames(e);
  std::vector<PlotPanel> panels;
  for (const JointRotationError& r : e.rotations) {
    PlotPanel panel;
    panel.title = r.role + " geodesic error (deg)";
    panel.x_label = "frame";
    panel.y_label = "deg";
    panel.series.push_back(
        Series("geodesic error", x, r.geodesic_error_deg, kEstimateColor, false));
    panels.push_back(panel);
  }
  PlotPanel pivot;
  pivot.title = "torso pivot error (mm)";
  pivot.x_label = "frame";
  pivot.y_label = "mm";
  pivot.series.push_back(Series("pivot error", x, e.torso_pivot_error_mm, kEstimateColor, false));
  panels.push_back(pivot);
  PlotPanel mpjpe;
  mpjpe.title = "MPJPE solid, PA-MPJPE dashed (mm)";
  mpjpe.x_label = "frame";
  mpjpe.y_label = "mm";
  mpjpe.series.push_back(Series("MPJPE", x, e.mpjpe_mm, kEstimateColor, false));
  mpjpe.series.push_back(Series("PA-MPJPE", x, e.pa_mpjpe_mm, kTruthColor, true));
  panels.push_back(mpjpe);
  return panels;
}

StatusOr<std::vector<std::string>> WriteTrackPlots(const TrackEvaluation& e,
                                                   const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create directory: " + ec.message());
  std::vector<std::string> written;
  const auto write = [&](const std::string& name, const std::vector<PlotPanel>& panels,
                         const PlotFigureOptions& options) -> Status {
    const std::string path = (fs::path(dir) / name).string();
    SFSAT_RETURN_IF_ERROR(WriteTextFile(path, RenderSvgFigure(panels, options)));
    written.push_back(path);
    return Status::Ok();
  };
  std::vector<std::string> blocks;
  for (const DofSeries& dof : e.dofs) {
    if (blocks.empty() || blocks.back() != dof.block) blocks.push_back(dof.block);
  }
  for (const std::string& block : blocks) {
    PlotFigureOptions options;
    options.title = block + ": estimated vs true";
    options.note = kNote;
    options.columns = 3;
    SFSAT_RETURN_IF_ERROR(write(FileStem(block) + ".svg", DofPanels(e, block), options));
  }
  PlotFigureOptions all;
  all.title = "Joint angles: estimated vs true";
  all.note = kNote;
  all.columns = 4;
  SFSAT_RETURN_IF_ERROR(write("joint_angles.svg", DofPanels(e, ""), all));
  PlotFigureOptions errors;
  errors.title = "Tracking errors per frame";
  errors.note = "geodesic |log(R_est^T R_true)| of each joint's rotation; positions in mm";
  errors.columns = 4;
  SFSAT_RETURN_IF_ERROR(write("errors.svg", ErrorPanels(e), errors));
  return written;
}

}  // namespace sfsat
