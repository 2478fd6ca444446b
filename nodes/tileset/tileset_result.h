#pragma once
// Tileset's output packet: where the tileset is and what it holds.

#include "graph/packet.h"
#include "nodes/tileset/build_tileset.h"

UTX_PORT_TYPE(utx::nodes::tileset::TilesetResult, "Tileset");
