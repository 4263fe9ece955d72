#include "sges/experiments/compare_figures.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "sges/core/format.h"
#include "sges/experiments/compare_plan.h"
#include "sges/experiments/plots.h"

namespace sges::experiments {
namespace {

const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                          "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string PaletteColor(std::size_t i) { return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))]; }

double Loss(const IterationRecord& r) { return r.loss; }
double Cosine(const IterationRecord& r) { return r.cosine; }
double Variance(const IterationRecord& r) { return r.variance; }
double Alpha(const IterationRecord& r) { return r.alpha; }

std::vector<const std::vector<IterationRecord>*> Histories(const std::vector<const RunRecord*>& runs) {
  std::vector<const std::vector<IterationRecord>*> out;
  for (const RunRecord* r : runs) out.push_back(&r->outcome.history);
  return out;
}

bool Has(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

std::string SeedsNote(const Comparison& c) {
  return "median over " + std::to_string(c.settings.seeds.size()) + " seeds, band: min-max";
}

// A figure of one panel per function, in two columns when there are several, each panel width x height
// pixels.
Figure PerFunctionFigure(const std::string& name, std::size_t functions, int width, int height) {
  Figure fig;
  fig.name = name;
  fig.cols = functions > 1 ? 2 : 1;
  fig.rows = static_cast<int>((functions + fig.cols - 1) / fig.cols);
  fig.width = width * fig.cols;
  fig.height = height * fig.rows;
  return fig;
}

// A panel of one of the Sphere figures, its legend outside on the right.
PlotPanel SpherePanel(const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  PlotPanel panel;
  panel.title = title;
  panel.xlabel = xlabel;
  panel.ylabel = ylabel;
  panel.key_position = "outside right top";
  return panel;
}

// Writes fig into dir and lists it in *entries with caption.
void Emit(const std::string& dir, const Figure& fig, const std::string& caption,
          std::vector<FigureEntry>* entries) {
  WriteFigure(dir, fig);
  entries->push_back({fig.name, caption});
}

// Emits the figure name of the one panel.
void EmitPanel(const std::string& dir, const std::string& name, PlotPanel panel, const std::string& caption,
               std::vector<FigureEntry>* entries) {
  Figure fig;
  fig.name = name;
  fig.panels.push_back(std::move(panel));
  Emit(dir, fig, caption, entries);
}

}  // namespace

std::vector<FigureEntry> WriteComparisonFigures(const std::string& dir, const Comparison& c) {
  const CompareSettings& s = c.settings;
  std::vector<FigureEntry> entries;
  const std::vector<double> fine = LinearGrid(0.0, static_cast<double>(s.budget), 201);
  const std::vector<double> coarse = LinearGrid(0.0, static_cast<double>(s.budget), 101);

  // Fig. 1: loss against evaluations on every function.
  {
    Figure fig = PerFunctionFigure("fig1_loss", s.funcs.size(), 620, 440);
    for (std::size_t f = 0; f < s.funcs.size(); ++f) {
      PlotPanel panel;
      panel.id = s.funcs[f];
      panel.title = FuncTitle(s.funcs[f]) + " (n = " + std::to_string(s.dim) + ")";
      panel.xlabel = "evaluations";
      panel.ylabel = "loss";
      panel.key = f == 0;
      panel.key_position = "bottom left";
      for (const auto& algo : s.algos) {
        auto runs = c.Select(RunKind::kGrid, s.funcs[f], algo);
        panel.series.push_back({AlgoTitle(algo), AlgoColor(algo),
                                MedianBand(Histories(runs), Loss, fine, Resample::kLast), true});
      }
      panel.log_y = SpansDecades(panel.series);
      fig.panels.push_back(panel);
    }
    Emit(dir, fig,
         "Fig. 1: loss against evaluations on each function (" + SeedsNote(c) +
             "; the loss axis is logarithmic where it spans decades).",
         &entries);
  }
  const bool sphere = Has(s.funcs, "sphere");

  // Fig. 2a: cosine between the estimate and the true gradient on Sphere.
  if (sphere) {
    PlotPanel panel =
        SpherePanel("Sphere: cosine with the true gradient", "evaluations", "cos(estimate, true gradient)");
    for (const auto& algo : s.algos) {
      if (!HasLearningRate(algo)) continue;
      auto runs = c.Select(RunKind::kGrid, "sphere", algo);
      panel.series.push_back({AlgoTitle(algo), AlgoColor(algo),
                              MedianBand(Histories(runs), Cosine, coarse, Resample::kWindowMean), true});
    }
    EmitPanel(dir, "fig2a_cosine", std::move(panel),
              "Fig. 2a: cosine similarity between the estimated and the true gradient on Sphere (mean over "
              "windows of " +
                  Str(static_cast<double>(s.budget) / 100) + " evaluations, " + SeedsNote(c) + ").",
              &entries);
  }

  // Fig. 2b: variance of the estimator on Sphere (the probe runs).
  if (sphere && s.variance_repeats >= 2 && (Has(s.algos, "es") || Has(s.algos, "sges"))) {
    PlotPanel panel = SpherePanel("Sphere: variance of the gradient estimator",
                                  "evaluations (probe evaluations not counted)", "E|g - E g|^2");
    for (const char* algo : {"es", "sges"}) {
      if (!Has(s.algos, algo)) continue;
      auto runs = c.Select(RunKind::kVariance, "sphere", algo);
      if (runs.empty()) continue;
      const auto points = MeasuredPoints(runs.front()->outcome.history, Variance);
      panel.series.push_back({AlgoTitle(algo), AlgoColor(algo),
                              MedianBand(Histories(runs), Variance, points, Resample::kWindowMean), true,
                              true});
    }
    panel.log_y = SpansDecades(panel.series);
    EmitPanel(dir, "fig2b_variance", std::move(panel),
              "Fig. 2b: variance of the gradient estimator on Sphere, from " +
                  std::to_string(s.variance_repeats) + " independent estimates at the iterate every " +
                  std::to_string(s.variance_every) + " iterations (" + SeedsNote(c) + ").",
              &entries);
  }

  // Fig. 2c: SGES on Sphere for several k.
  if (sphere && Has(s.algos, "sges") && !s.ks.empty()) {
    PlotPanel panel = SpherePanel("Sphere: SGES with different k", "evaluations", "loss");
    for (std::size_t i = 0; i < s.ks.size(); ++i) {
      const int k = s.ks[i];
      auto runs = k == s.k ? c.Select(RunKind::kGrid, "sphere", "sges")
                           : c.Select(RunKind::kSubspace, "sphere", "sges", k);
      panel.series.push_back({"k = " + std::to_string(k), PaletteColor(i),
                              MedianBand(Histories(runs), Loss, fine, Resample::kLast), true});
    }
    panel.log_y = SpansDecades(panel.series);
    EmitPanel(dir, "fig2c_k", std::move(panel),
              "Fig. 2c: SGES on Sphere with subspace dimension k (warm-up Tw = k; " + SeedsNote(c) + ").",
              &entries);
  }

  // alpha of SGES over the run, one panel per function (the curves coincide where alpha sits at a clamp).
  if (Has(s.algos, "sges")) {
    Figure fig = PerFunctionFigure("alpha", s.funcs.size(), 520, 340);
    const double per_iteration = 2.0 * s.pop;
    for (std::size_t f = 0; f < s.funcs.size(); ++f) {
      PlotPanel panel;
      panel.id = s.funcs[f];
      panel.title = "SGES on " + FuncTitle(s.funcs[f]);
      panel.xlabel = "iterations";
      panel.ylabel = "alpha";
      panel.key = false;
      panel.yrange = "[0:1]";
      auto band = MedianBand(Histories(c.Select(RunKind::kGrid, s.funcs[f], "sges")), Alpha, coarse,
                             Resample::kWindowMean);
      for (auto& point : band) point.x /= per_iteration;
      panel.series.push_back({FuncTitle(s.funcs[f]), AlgoColor("sges"), band, true});
      fig.panels.push_back(panel);
    }
    Emit(dir, fig,
         "alpha of SGES (the probability of drawing a direction from the gradient subspace) over the "
         "iterations on each function (mean over windows of " +
             Str(static_cast<double>(s.budget) / 100 / per_iteration) + " iterations, " + SeedsNote(c) + ").",
         &entries);
  }
  return entries;
}

}  // namespace sges::experiments
