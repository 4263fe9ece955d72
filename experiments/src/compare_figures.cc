#include "sges/experiments/compare_figures.h"

#include <algorithm>
#include <cmath>

#include "sges/core/format.h"
#include "sges/experiments/plots.h"

namespace sges::experiments {
namespace {

std::string AlgoColor(const std::string& algo) {
  if (algo == "es") return "#555555";
  if (algo == "ges") return "#1f77b4";
  if (algo == "sges") return "#d62728";
  if (algo == "asebo") return "#2ca02c";
  if (algo == "cmaes") return "#9467bd";
  if (algo == "sep-cmaes") return "#8c564b";
  if (algo == "ipop-cmaes") return "#e377c2";
  if (algo == "bipop-cmaes") return "#17becf";
  return "#ff7f0e";
}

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

}  // namespace

std::vector<FigureEntry> WriteComparisonFigures(const std::string& dir, const Comparison& c) {
  const CompareSettings& s = c.settings;
  std::vector<FigureEntry> entries;
  const std::vector<double> fine = LinearGrid(0.0, static_cast<double>(s.budget), 201);
  const std::vector<double> coarse = LinearGrid(0.0, static_cast<double>(s.budget), 101);

  // Fig. 1: loss against evaluations on every function.
  {
    Figure fig;
    fig.name = "fig1_loss";
    fig.cols = s.funcs.size() > 1 ? 2 : 1;
    fig.rows = static_cast<int>((s.funcs.size() + fig.cols - 1) / fig.cols);
    fig.width = 620 * fig.cols;
    fig.height = 440 * fig.rows;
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
    WriteFigure(dir, fig);
    entries.push_back({fig.name, "Fig. 1: loss against evaluations on each function (" + SeedsNote(c) +
                                     "; the loss axis is logarithmic where it spans decades)."});
  }
  const bool sphere = Has(s.funcs, "sphere");

  // Fig. 2a: cosine between the estimate and the true gradient on Sphere.
  if (sphere) {
    Figure fig;
    fig.name = "fig2a_cosine";
    PlotPanel panel;
    panel.title = "Sphere: cosine with the true gradient";
    panel.xlabel = "evaluations";
    panel.ylabel = "cos(estimate, true gradient)";
    panel.key_position = "outside right top";
    for (const auto& algo : s.algos) {
      if (!HasLearningRate(algo)) continue;
      auto runs = c.Select(RunKind::kGrid, "sphere", algo);
      panel.series.push_back({AlgoTitle(algo), AlgoColor(algo),
                              MedianBand(Histories(runs), Cosine, coarse, Resample::kWindowMean), true});
    }
    fig.panels.push_back(panel);
    WriteFigure(dir, fig);
    entries.push_back({fig.name,
                       "Fig. 2a: cosine similarity between the estimated and the true gradient on "
                       "Sphere (mean over windows of " +
                           Str(static_cast<double>(s.budget) / 100) + " evaluations, " + SeedsNote(c) +
                           ")."});
  }

  // Fig. 2b: variance of the estimator on Sphere (the probe runs).
  if (sphere && s.variance_repeats >= 2 && (Has(s.algos, "es") || Has(s.algos, "sges"))) {
    Figure fig;
    fig.name = "fig2b_variance";
    PlotPanel panel;
    panel.title = "Sphere: variance of the gradient estimator";
    panel.xlabel = "evaluations (probe evaluations not counted)";
    panel.ylabel = "E|g - E g|^2";
    panel.key_position = "outside right top";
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
    fig.panels.push_back(panel);
    WriteFigure(dir, fig);
    entries.push_back({fig.name, "Fig. 2b: variance of the gradient estimator on Sphere, from " +
                                     std::to_string(s.variance_repeats) +
                                     " independent estimates at the iterate "
                                     "every " +
                                     std::to_string(s.variance_every) + " iterations (" + SeedsNote(c) +
                                     ")."});
  }

  // Fig. 2c: SGES on Sphere for several k.
  if (sphere && Has(s.algos, "sges") && !s.ks.empty()) {
    Figure fig;
    fig.name = "fig2c_k";
    PlotPanel panel;
    panel.title = "Sphere: SGES with different k";
    panel.xlabel = "evaluations";
    panel.ylabel = "loss";
    panel.key_position = "outside right top";
    for (std::size_t i = 0; i < s.ks.size(); ++i) {
      const int k = s.ks[i];
      auto runs = k == s.k ? c.Select(RunKind::kGrid, "sphere", "sges")
                           : c.Select(RunKind::kSubspace, "sphere", "sges", k);
      panel.series.push_back({"k = " + std::to_string(k), PaletteColor(i),
                              MedianBand(Histories(runs), Loss, fine, Resample::kLast), true});
    }
    panel.log_y = SpansDecades(panel.series);
    fig.panels.push_back(panel);
    WriteFigure(dir, fig);
    entries.push_back({fig.name, "Fig. 2c: SGES on Sphere with subspace dimension k (warm-up Tw = k; " +
                                     SeedsNote(c) + ")."});
  }

  // alpha of SGES over the run, one panel per function (the curves coincide where alpha sits at a clamp).
  if (Has(s.algos, "sges")) {
    Figure fig;
    fig.name = "alpha";
    fig.cols = s.funcs.size() > 1 ? 2 : 1;
    fig.rows = static_cast<int>((s.funcs.size() + fig.cols - 1) / fig.cols);
    fig.width = 520 * fig.cols;
    fig.height = 340 * fig.rows;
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
    WriteFigure(dir, fig);
    entries.push_back({fig.name,
                       "alpha of SGES (the probability of drawing a direction from the gradient "
                       "subspace) over the iterations on each function (mean over windows of " +
                           Str(static_cast<double>(s.budget) / 100 / per_iteration) + " iterations, " +
                           SeedsNote(c) + ")."});
  }
  return entries;
}

}  // namespace sges::experiments
