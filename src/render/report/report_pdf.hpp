#pragma once
// report.pdf: the report on A4 pages, drawn with Cairo (not a browser): the same content as report.html,
// text set by Pango in Latin Modern (fonts embedded as subsets), the figures replayed as vectors from
// recording surfaces, display equations laid out here from the formula trees, a strip of key frames
// instead of the video, an outline (bookmarks) of sections, tables and figures, and metadata (title,
// author, subject, keywords, creator; a date only with SOURCE_DATE_EPOCH, as the figures).
//
// User text (the mechanism's name, the input file) is escaped for Pango markup (g_markup_escape_text).
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "../figures/figure.hpp"
#include "report.hpp"

namespace equibal::render {

// `figures` must hold every name of report_figure_names(report). When the report has an animation,
// `key_frames` gives its strip; it is called only when the writer reaches it, so the animation can still
// be encoding while the pages before it are drawn.
using KeyFrameSource = std::function<std::vector<KeyFrame>()>;
std::string report_pdf(const Report& report, const std::vector<Figure>& figures, std::string_view creator,
                       const KeyFrameSource& key_frames = {});

// A4 [pt]
inline constexpr double kA4Width = 595.2756, kA4Height = 841.8898;

}  // namespace equibal::render
