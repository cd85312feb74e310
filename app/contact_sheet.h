#pragma once
// The layout of `metamorph render --sheet K`: which K frames, in how many rows, and the ffmpeg
// filter graph that stacks their images into one picture with each cell labelled with its t.
// Rows hold at most six cells and are as even as possible; a shorter last row is centred on
// the background colour, so a sheet never shows an empty (black) cell.

#include <string>
#include <vector>

namespace metamorph {

struct SheetLayout {
  int cells = 0;
  int columns = 0;
  int rows = 0;
};

struct SheetCell {
  int x = 0, y = 0;  ///< top-left corner in the sheet, in pixels
};

/// \pre cells >= 1
SheetLayout sheet_layout(int cells);

/// The labels' font size and the height of the band under each image that holds its label.
int sheet_font_size(int image_height);
int sheet_label_band(int image_height);

/// Positions of the cells, row by row; the last row centred.
std::vector<SheetCell> sheet_cells(const SheetLayout& layout, int cell_width, int cell_height);

/// `cells` frame indices spread evenly over 0..frames-1, first and last included.
/// \pre 2 <= cells <= frames
std::vector<int> sheet_frame_indices(int frames, int cells);

/// The labels of the cells, e.g. "t = 0.40". Every cell is framed on its own frame, so when
/// the frames' sizes (bounding-box diagonals) on the sheet differ by more than 1.5 times, each
/// label also gives its frame's size against the first cell's: "t = 0.40  size ×0.213".
/// \pre times.size() == diagonals.size(), diagonals > 0
std::vector<std::string> sheet_labels(const std::vector<double>& times,
                                      const std::vector<double>& diagonals);

/// An ffmpeg -filter_complex graph: inputs 0..cells-1 are the (transparent-background) images,
/// the output [sheet] is them stacked on `background` (RRGGBB hex), each cell an image with its
/// label in a band below it: columns * image_width by rows * (image_height + band) pixels.
/// \pre labels.size() == layout.cells
std::string sheet_filter_graph(const SheetLayout& layout, int image_width, int image_height,
                               const std::vector<std::string>& labels,
                               const std::string& background);

}  // namespace metamorph
