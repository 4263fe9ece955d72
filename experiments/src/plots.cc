#include "sges/experiments/plots.h"

#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include "sges/core/atomic_file.h"

namespace sges::experiments {
namespace {

std::string Slug(const std::string& text) {
  std::string slug;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      slug += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!slug.empty() && slug.back() != '-') {
      slug += '-';
    }
  }
  while (!slug.empty() && slug.back() == '-') slug.pop_back();
  return slug.empty() ? "x" : slug;
}

// A gnuplot double-quoted string whose text shows literally in enhanced mode, except for '^' (superscript).
std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '_' || c == '@' || c == '&' || c == '~' || c == '{' || c == '}') {
      out += "\\\\";
      out += c;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string ShellQuoted(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string Number(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

std::string DataFileName(const Figure& figure, std::size_t p, std::size_t s) {
  const PlotPanel& panel = figure.panels[p];
  std::string name = "data/" + figure.name + "_";
  if (figure.panels.size() > 1) name += (panel.id.empty() ? std::to_string(p + 1) : Slug(panel.id)) + "_";
  return name + Slug(panel.series[s].title) + ".dat";
}

std::string Body(const Figure& figure) {
  std::ostringstream gp;
  gp << "reset\n";
  const bool multi = figure.panels.size() > 1;
  if (multi) gp << "set multiplot layout " << figure.rows << "," << figure.cols << "\n";
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const PlotPanel& panel = figure.panels[p];
    gp << "set title " << Quoted(panel.title) << "\n";
    gp << "set xlabel " << Quoted(panel.xlabel) << "\n";
    gp << "set ylabel " << Quoted(panel.ylabel) << "\n";
    gp << "set grid\n";
    gp << "unset label 1\n";
    if (panel.log_y) {
      gp << "set logscale y\nset format y \"10^{%L}\"\n";
    } else {
      gp << "unset logscale y\nset format y \"%g\"\n";
    }
    gp << (panel.yrange.empty() ? std::string("set autoscale y") : "set yrange " + panel.yrange) << "\n";
    if (panel.key) {
      gp << "set key " << panel.key_position << " opaque box\n";
    } else {
      gp << "unset key\n";
    }
    std::vector<std::string> items;
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const PlotSeries& series = panel.series[s];
      if (series.points.empty()) continue;
      std::string file = "'";  // appended: GCC 12 warns (-Wrestrict, falsely) on "'" + std::string&&
      file += DataFileName(figure, p, s);
      file += '\'';
      const std::string color = "rgb " + Quoted(series.color);
      if (series.band) {
        items.push_back(file + " using 1:3:4 with filledcurves fillcolor " + color +
                        " fillstyle transparent solid 0.18 noborder notitle");
      }
      items.push_back(file + " using 1:2 with " +
                      (series.marks ? "linespoints pointtype 7 pointsize 0.6" : "lines") +
                      " linewidth 2 linecolor " + color + " title " + Quoted(series.title));
    }
    if (items.empty()) {
      gp << "unset logscale y\nunset key\nset label 1 \"no data\" at graph 0.5, 0.5 center\n"
         << "plot [0:1] [0:1] NaN notitle\n";
      continue;
    }
    gp << "plot ";
    for (std::size_t i = 0; i < items.size(); ++i) gp << (i ? ", \\\n     " : "") << items[i];
    gp << "\n";
  }
  if (multi) gp << "unset multiplot\n";
  return gp.str();
}

}  // namespace

void WriteFigure(const std::string& dir, const Figure& figure) {
  std::filesystem::create_directories(std::filesystem::path(dir) / "data");
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    for (std::size_t s = 0; s < figure.panels[p].series.size(); ++s) {
      const PlotSeries& series = figure.panels[p].series[s];
      std::ostringstream data;
      data << "# " << figure.panels[p].title << ": " << series.title << "\n# x median min max count\n";
      for (const BandPoint& b : series.points) {
        data << Number(b.x) << " " << Number(b.median) << " " << Number(b.min) << " " << Number(b.max) << " "
             << b.count << "\n";
      }
      WriteFileAtomically((std::filesystem::path(dir) / DataFileName(figure, p, s)).string(), data.str());
    }
  }
  const std::string body = Body(figure);
  std::ostringstream gp;
  gp << "# Written by `sges compare`; redraw with `gnuplot " << figure.name << ".gp` in this directory.\n";
  gp << "set terminal pngcairo size " << figure.width << "," << figure.height
     << " enhanced font \"sans,10\" background \"#ffffff\"\n";
  gp << "set output '" << figure.name << ".png'\n" << body << "unset output\n";
  gp << "set terminal svg size " << figure.width << "," << figure.height
     << " dynamic enhanced font \"sans,10\" background \"#ffffff\"\n";
  gp << "set output '" << figure.name << ".svg'\n" << body << "unset output\n";
  WriteFileAtomically((std::filesystem::path(dir) / (figure.name + ".gp")).string(), gp.str());
}

bool HaveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

bool DrawFigure(const std::string& dir, const std::string& name, std::string* error) {
  const std::string cmd = "cd " + ShellQuoted(dir) + " && gnuplot " + ShellQuoted(name + ".gp") + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    *error = "could not start gnuplot";
    return false;
  }
  std::string output;
  char buf[4096];
  while (std::size_t got = std::fread(buf, 1, sizeof(buf), pipe)) output.append(buf, got);
  const int status = pclose(pipe);
  if (status != 0 || !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
    *error = "gnuplot " + name + ".gp failed: " + output;
    return false;
  }
  return true;
}

bool SpansDecades(const std::vector<PlotSeries>& series, double ratio) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const auto& s : series) {
    for (const auto& b : s.points) {
      for (double v : {b.median, b.min, b.max}) {
        if (std::isfinite(v) && v > 0) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
    }
  }
  return hi > 0 && hi / lo > ratio;
}

}  // namespace sges::experiments
