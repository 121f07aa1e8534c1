#include "anim/report.h"

#include <algorithm>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "util/atomic_file.h"

namespace sleight {

Image8 PlotSeries(const std::vector<double>& values, const std::string& title, const std::string& y_label, int width,
                  int height) {
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 50, right = 12, top = 28, bottom = 30;
  const double top_value = std::max(1.0, values.empty() ? 1.0 : *std::max_element(values.begin(), values.end()) * 1.1);
  const auto x_of = [&](size_t i) { return left + int((width - left - right) * double(i) / std::max<size_t>(1, values.size() - 1)); };
  const auto y_of = [&](double v) { return height - bottom - int((height - top - bottom) * v / top_value); };
  const cv::Scalar grey(200, 200, 200), ink(40, 40, 40);
  for (int k = 0; k <= 4; ++k) {
    const double v = top_value * k / 4;
    cv::line(canvas, {left, y_of(v)}, {width - right, y_of(v)}, grey);
    char label[32];
    std::snprintf(label, sizeof label, "%.0f", v);
    cv::putText(canvas, label, {8, y_of(v) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  }
  for (size_t i = 1; i < values.size(); ++i)
    cv::line(canvas, {x_of(i - 1), y_of(values[i - 1])}, {x_of(i), y_of(values[i])}, cv::Scalar(30, 90, 200), 2,
             cv::LINE_AA);
  cv::putText(canvas, title, {left, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1, cv::LINE_AA);
  cv::putText(canvas, y_label + " / frame", {left, height - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  Image8 out(width, height, 3);
  for (int y = 0; y < height; ++y) std::memcpy(out.row(y), canvas.ptr(y), size_t(width) * 3);
  return out;
}

std::string EscapeHtml(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void WriteHtmlReport(const std::string& path, const std::string& title, const std::vector<ReportSection>& sections) {
  std::string html = "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>" + EscapeHtml(title) +
                     "</title>\n<style>body{font-family:sans-serif;max-width:1400px;margin:2em auto;color:#222}"
                     "pre{background:#f4f4f4;padding:.6em;overflow-x:auto}img,video{max-width:100%}"
                     "table{border-collapse:collapse}td,th{padding:.2em .8em;border-bottom:1px solid #ddd;text-align:left}"
                     "</style></head><body>\n<h1>" + EscapeHtml(title) + "</h1>\n";
  for (const ReportSection& s : sections) html += "<h2>" + EscapeHtml(s.heading) + "</h2>\n" + s.html + "\n";
  html += "</body></html>\n";
  WriteFileAtomically(path, html);
}

}  // namespace sleight
