#include "generator/report/plot.h"

#include "generator/report/chart_layout.h"
#include "generator/report/raster_canvas.h"
#include "generator/report/svg_canvas.h"
#include "generator/report/text_file.h"
#include "render/image/image_io.h"

namespace handforge::generator {

cv::Mat3b render_image(const Chart& chart) { return rasterize(layout_chart(chart)); }

void render_png(const Chart& chart, const std::string& path) { render::write_rgb_png(path, render_image(chart)); }

std::string to_svg(const Chart& chart) { return to_svg(layout_chart(chart), chart.title); }

void write_svg(const Chart& chart, const std::string& path) { write_text_file(path, to_svg(chart)); }

}  // namespace handforge::generator
