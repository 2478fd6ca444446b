#pragma once
// Bake's result: what was written for one tile, and how well the atlas was used.

#include <cstddef>
#include <filesystem>
#include <vector>

#include "graph/packet.h"

namespace utx::nodes {

struct BakedTile {
  std::filesystem::path obj_path;
  std::filesystem::path mtl_path;
  std::filesystem::path glb_path;         // empty when glTF output was switched off
  std::filesystem::path faces_json_path;  // the per-face sidecar
  std::vector<std::filesystem::path> page_paths;

  std::size_t faces = 0;            // of the tile's mesh, overlap included; the counts below are of these
  // What the files hold (nodes/bake/cell_delivery.h): the faces in the tile's cell, the pieces of
  // those crossing its lines included; faces left to a neighbour; faces cut at a cell line.
  std::size_t delivered_faces = 0;
  std::size_t dropped_faces = 0;
  std::size_t cut_faces = 0;
  std::size_t textured_faces = 0;
  std::size_t filled_faces = 0;      // no usable photo; coloured from the textured faces around them
  std::size_t untextured_faces = 0;  // no usable photo and not filled: the grey material
  std::size_t charts = 0;
  std::size_t split_faces = 0;  // faces moved out of their patch's chart because they overlapped in projection
  std::size_t scaled_charts = 0;  // charts shrunk to fit a page
  std::size_t pages = 0;
  std::size_t page_texels = 0;   // sum over pages of width * height
  double atlas_fill = 0;         // chart rectangles (padding included) / page texels
  double covered_fill = 0;       // texels that lie inside a face / page texels
  // Median (over the photo-textured surface area) of a texel's side on the surface, metres: the
  // ground resolution the photos give, at texel_density 1.
  double texel_ground_m = 0;

  double chart_seconds = 0;
  double pack_seconds = 0;
  double sample_seconds = 0;  // texel sampling and dilation
  double write_seconds = 0;   // PNG encoding, OBJ, glTF, sidecar, commit
  double total_seconds = 0;
};

}  // namespace utx::nodes

UTX_PORT_TYPE(utx::nodes::BakedTile, "BakedTile");
