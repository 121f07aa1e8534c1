// The demo's one-page report: a line plot of a series and the HTML page.
#pragma once

#include <string>
#include <vector>

#include "util/image.h"

namespace sleight {

// A line plot of `values` (one per frame) with a title, a y axis from 0
// with labelled ticks and its unit ("degrees"), and an x axis with labelled
// ticks and its unit ("frame (30 fps)").
Image8 PlotSeries(const std::vector<double>& values, const std::string& title,
                  const std::string& y_unit, const std::string& x_unit, int width = 720,
                  int height = 240);

struct ReportSection {
  std::string heading;
  std::string html;  // trusted: built by the caller from escaped text
};

// Text made safe for HTML.
std::string EscapeHtml(const std::string& text);

// One page: a title, the sections in order. Written atomically.
void WriteHtmlReport(const std::string& path, const std::string& title,
                     const std::vector<ReportSection>& sections);

}  // namespace sleight
