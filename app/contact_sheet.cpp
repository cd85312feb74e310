#include "contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace metamorph {

SheetLayout sheet_layout(int cells) {
  constexpr int max_columns = 6;  // wider sheets are hard to view on a screen or a page
  const int rows = (cells + max_columns - 1) / max_columns;
  return {.cells = cells, .columns = (cells + rows - 1) / rows, .rows = rows};
}

int sheet_font_size(int image_height) { return std::max(14, image_height / 12); }

int sheet_label_band(int image_height) { return 2 * sheet_font_size(image_height); }

std::vector<SheetCell> sheet_cells(const SheetLayout& layout, int cell_width, int cell_height) {
  std::vector<SheetCell> cells;
  for (int i = 0; i < layout.cells; ++i) {
    const int row = i / layout.columns, column = i % layout.columns;
    const int in_row = std::min(layout.columns, layout.cells - row * layout.columns);
    const int indent = (layout.columns - in_row) * cell_width / 2;
    cells.push_back({.x = indent + column * cell_width, .y = row * cell_height});
  }
  return cells;
}

std::vector<int> sheet_frame_indices(int frames, int cells) {
  std::vector<int> indices;
  for (int i = 0; i < cells; ++i)
    indices.push_back(static_cast<int>(std::lround(double(i) * (frames - 1) / (cells - 1))));
  return indices;
}

std::vector<std::string> sheet_labels(const std::vector<double>& times,
                                      const std::vector<double>& diagonals) {
  constexpr double size_change = 1.5;  // below it the pictures show the sizes well enough
  const auto [smallest, largest] = std::minmax_element(diagonals.begin(), diagonals.end());
  const bool say_size = !diagonals.empty() && *largest > size_change * *smallest;
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < times.size(); ++i) {
    char text[64];
    if (say_size)
      std::snprintf(text, sizeof text, "t = %.2f  size \u00d7%.3g", times[i],
                    diagonals[i] / diagonals.front());
    else
      std::snprintf(text, sizeof text, "t = %.2f", times[i]);
    labels.push_back(text);
  }
  return labels;
}

std::string sheet_filter_graph(const SheetLayout& layout, int image_width, int image_height,
                               const std::vector<std::string>& labels,
                               const std::string& background) {
  const int cell_height = image_height + sheet_label_band(image_height);
  const std::vector<SheetCell> cells = sheet_cells(layout, image_width, cell_height);
  std::string graph, positions;
  for (int i = 0; i < layout.cells; ++i) {
    graph.append(1, '[').append(std::to_string(i)).append(":v]");
    if (i > 0) positions += '|';
    positions += std::to_string(cells[i].x) + "_" + std::to_string(cells[i].y);
  }
  // xstack leaves the label bands and the space beside a centred last row transparent; the
  // overlay fills them (and the images' own transparent background) with one colour.
  graph += "xstack=inputs=" + std::to_string(layout.cells) + ":layout=" + positions +
           ":fill=0x00000000[cells];\n";
  const std::string size = std::to_string(layout.columns * image_width) + "x" +
                           std::to_string(layout.rows * cell_height);
  graph += "color=c=0x" + background + ":s=" + size + ":d=1[background];\n";
  graph += "[background][cells]overlay=shortest=1:format=rgb";
  const std::string font = std::to_string(sheet_font_size(image_height));
  for (int i = 0; i < layout.cells; ++i)
    graph += ",\ndrawtext=font=Sans:fontsize=" + font +
             ":fontcolor=0xf0f0f0:expansion=none:text='" + labels[i] +
             "':x=" + std::to_string(cells[i].x) + "+(" + std::to_string(image_width) +
             "-tw)/2:y=" + std::to_string(cells[i].y + image_height) + "+(" +
             std::to_string(sheet_label_band(image_height)) + "-th)/2";
  return graph + ",\nformat=rgb24[sheet]";
}

}  // namespace metamorph
