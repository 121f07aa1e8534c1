#include "anim/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "util/atomic_file.h"

namespace sleight {

namespace {
// A "nice" tick step (1, 2 or 5 times a power of ten) giving at most
// `max_ticks` intervals over [0, span].
double NiceStep(double span, int max_ticks) {
  const double raw = std::max(span, 1e-12) / max_ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw) return m * power;
  return 10 * power;
}

std::string TickLabel(double v, double step) {
  char label[32];
  const int decimals = step >= 1 ? 0 : int(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(label, sizeof label, "%.*f", decimals, v);
  return label;
}
}  // namespace

Image8 PlotSeries(const std::vector<double>& values, const std::string& title,
                  const std::string& y_unit, const std::string& x_unit, int width,
                  int height) {
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 56, right = 16, top = 40, bottom = 44;
  const double largest =
      values.empty() ? 0 : *std::max_element(values.begin(), values.end());
  const double y_step = NiceStep(largest > 0 ? largest * 1.05 : 1, 5);
  const double top_value = y_step * std::max(1.0, std::ceil(largest * 1.05 / y_step));
  const double last = double(std::max<size_t>(1, values.size()) - 1);
  const auto x_of = [&](double i) {
    return left + int(std::lround((width - left - right) * i / std::max(1.0, last)));
  };
  const auto y_of = [&](double v) {
    return height - bottom - int(std::lround((height - top - bottom) * v / top_value));
  };
  const cv::Scalar grey(215, 215, 215), ink(40, 40, 40);
  const auto text = [&](const std::string& t, cv::Point at, double scale) {
    cv::putText(canvas, t, at, cv::FONT_HERSHEY_SIMPLEX, scale, ink, 1, cv::LINE_AA);
  };
  const auto text_width = [](const std::string& t, double scale) {
    int baseline = 0;
    return cv::getTextSize(t, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
  };
  // The y axis: grid lines and labelled ticks, its unit above it.
  for (double v = 0; v <= top_value + y_step / 2; v += y_step) {
    cv::line(canvas, {left, y_of(v)}, {width - right, y_of(v)}, grey);
    const std::string label = TickLabel(v, y_step);
    text(label, {left - 6 - text_width(label, 0.4), y_of(v) + 4}, 0.4);
  }
  text(y_unit, {6, top - 10}, 0.4);
  // The x axis: ticks under it, labelled, and its unit centred below.
  const double x_step = NiceStep(last, 10);
  cv::line(canvas, {left, height - bottom}, {width - right, height - bottom}, ink);
  cv::line(canvas, {left, top}, {left, height - bottom}, ink);
  for (double i = 0; i <= last + x_step / 2; i += x_step) {
    cv::line(canvas, {x_of(i), height - bottom}, {x_of(i), height - bottom + 4}, ink);
    const std::string label = TickLabel(i, x_step);
    text(label, {x_of(i) - text_width(label, 0.4) / 2, height - bottom + 18}, 0.4);
  }
  text(x_unit, {left + (width - left - right - text_width(x_unit, 0.45)) / 2, height - 8},
       0.45);
  for (size_t i = 1; i < values.size(); ++i)
    cv::line(canvas, {x_of(double(i - 1)), y_of(values[i - 1])},
             {x_of(double(i)), y_of(values[i])}, cv::Scalar(30, 90, 200), 2, cv::LINE_AA);
  text(title, {left, 20}, 0.5);
  Image8 out(width, height, 3);
  for (int y = 0; y < height; ++y)
    std::memcpy(out.row(y), canvas.ptr(y), size_t(width) * 3);
  return out;
}

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void WriteHtmlReport(const std::string& path, const std::string& title,
                     const std::vector<ReportSection>& sections) {
  std::string html =
      "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>" + EscapeHtml(title) +
      "</title>\n<style>body{font-family:sans-serif;max-width:1400px;margin:2em "
      "auto;color:#222}"
      "pre{background:#f4f4f4;padding:.6em;overflow-x:auto}img,video{max-width:100%}"
      "table{border-collapse:collapse}td,th{padding:.2em .8em;border-bottom:1px solid "
      "#ddd;text-align:left}"
      "</style></head><body>\n<h1>" +
      EscapeHtml(title) + "</h1>\n";
  for (const ReportSection& s : sections)
    html += "<h2>" + EscapeHtml(s.heading) + "</h2>\n" + s.html + "\n";
  html += "</body></html>\n";
  WriteFileAtomically(path, html);
}

}  // namespace sleight
