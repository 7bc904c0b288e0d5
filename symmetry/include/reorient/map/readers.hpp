#pragma once
/// @file
/// Map readers: WKT, GeoJSON, ROS map_server occupancy grids.
///
/// Every reader is a small pure function from text (or a file) to a Map; on malformed input it throws
/// reorient::InputError naming the source, the element (line:column, feature index, YAML key) and the
/// problem. A reader never returns an empty map: a file without any element is an error. Every map a
/// reader returns passes validate(). The formats are described for map authors in docs/map-formats.md.

#include <string>

#include "reorient/map/map.hpp"

namespace reorient {

/// Well-known text: one or more geometries separated by whitespace, ';' or newlines; '#' starts a comment
/// that runs to the end of the line. POINT, MULTIPOINT, LINESTRING, MULTILINESTRING, POLYGON,
/// MULTIPOLYGON, GEOMETRYCOLLECTION (nested up to 32 deep). Labels are the geometry kind: "point",
/// "linestring", "polygon". `source` names the text in messages ("<source>:<line>:<column>: <problem>");
/// each element's source is "<source>:<line>" of the line where its geometry starts.
Map read_wkt(const std::string& text, const std::string& source = "<wkt>");
Map read_wkt_file(const std::string& path);

/// GeoJSON FeatureCollection in metric coordinates; each feature's label is `properties.label`
/// (a non-empty string), or the geometry kind as for WKT when absent. Features are numbered from 0 in
/// messages and element sources ("<source>: feature <i>").
Map read_geojson(const std::string& text, const std::string& source = "<geojson>");
Map read_geojson_file(const std::string& path);

/// ROS map_server map: the YAML (image, resolution, origin, negate, occupied_thresh, free_thresh,
/// optional mode: trinary | scale | raw) and its PGM/PNG image, relative to the YAML's folder.
/// Occupied cells become polygons with holes (label "wall") traced with OpenCV contours through the
/// centres of the boundary cells; a contour of one cell becomes a point, a one-cell-wide straight run a
/// polyline. Occupied blobs smaller than `params.min_blob_cells` are dropped as speckle and counted in
/// Map::speckle_blobs / speckle_cells. Map::resolution is set to the grid's resolution. The image must be
/// a PNG or netpbm (PGM, PPM, PBM) image, told by its first bytes: no other decoder sees the bytes (OpenCV's
/// DICOM decoder aborts the process on some malformed files). An image of more than 2^28 cells is refused
/// from its header, before decoding, and so is a placement whose cells would not have finite,
/// distinguishable world coordinates (a cell must span 2^20 steps of a double there). Throws
/// InvalidArgument for bad params.
Map read_ros_grid(const std::string& yaml_path, const GridReadParams& params = {});

/// The same from memory: `yaml_text` is the YAML and `image_bytes` the encoded image; the `image` key is
/// still required but only names the image in messages. `source` names the YAML in messages and element
/// sources. read_ros_grid is this after reading the two files, with the image named by its resolved path.
Map read_ros_grid_from_memory(const std::string& yaml_text, const std::string& image_bytes,
                              const std::string& source = "<ros grid>", const GridReadParams& params = {});

}  // namespace reorient
