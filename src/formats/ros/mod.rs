//! ROS `map_server` / `map_saver` occupancy maps: a flat YAML file next to a PGM
//! image, loaded into a binary [`Grid`] (unknown cells blocked unless asked).
//!
//! Pixel rule, as in ROS `map_server` (`image_loader.cpp`) and nav2 (`map_io.cpp`):
//! with maxval m, occ = (m - p) / m, or p / m with `negate`; occ > occupied_thresh
//! is occupied, occ < free_thresh free, anything else unknown. ROS gives scale
//! mode's in-between cells graded costs 1..=99; a binary grid counts them unknown.
//! Raw mode follows nav2: the pixel, read on a 0..=255 scale, is the occupancy in
//! percent; above 100 (205, 255) it is unknown, and `negate` does not apply (ROS 1
//! negated raw pixels into meaningless int8 values). ROS hands raw percentages on
//! unthresholded; for a binary grid we cut v / 100 with the same thresholds.
//! The origin's yaw is reported in [`RosMap::yaw`] but not applied: the grid
//! stays axis-aligned, as most ROS consumers treat it.

pub mod pgm;
pub mod yaml;

pub use pgm::{decode_pgm, encode_pgm, Pgm};
pub use yaml::{parse_ros_yaml, RosMapMeta, RosMapMode};

use crate::sim::grid::Grid;
use glam::DVec2;
use std::path::Path;
use yaml::{check_meta, yaml_string};

/// How unknown cells (between the thresholds) are treated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RosMapOptions {
    /// Treat unknown cells as free (default false: unknown is blocked for planning).
    pub unknown_as_free: bool,
}

/// A loaded map: the binary grid plus how each cell was classified.
#[derive(Clone, Debug, PartialEq)]
pub struct RosMap {
    /// The grid (true = blocked); the image's bottom-left pixel sits at the origin.
    pub grid: Grid,
    /// The origin's yaw in radians, reported but not applied to the grid.
    pub yaw: f64,
    /// Number of cells between the thresholds.
    pub unknown_cells: usize,
    /// Number of cells above the occupied threshold.
    pub occupied_cells: usize,
    /// Number of cells below the free threshold.
    pub free_cells: usize,
    /// The YAML's `image` value, as written.
    pub image: String,
}

/// Builds the grid from metadata and image.
pub fn ros_map_from_parts(
    meta: &RosMapMeta,
    pgm: &Pgm,
    opts: RosMapOptions,
    yaml_name: &str,
) -> Result<RosMap, String> {
    check_meta(meta, yaml_name)?;
    let img = &meta.image;
    if pgm.maxval == 0 {
        return Err(format!("{img}: maxval 0 must be from 1 to 65535"));
    }
    let (w, h) = (pgm.width, pgm.height);
    if w.checked_mul(h) != Some(pgm.pixels.len()) {
        return Err(format!("{img}: {} pixels do not fill a {w}x{h} image", pgm.pixels.len()));
    }
    let origin = DVec2::new(meta.origin[0], meta.origin[1]);
    let mut grid = Grid::new(w, h, meta.resolution, origin).map_err(|e| format!("{yaml_name}: {e}"))?;
    let mut counts = [0usize; 3]; // free, occupied, unknown: indexed by class
    for (i, &p) in pgm.pixels.iter().enumerate() {
        let class = classify(p, pgm.maxval, meta);
        counts[class.map_or(2, usize::from)] += 1;
        // Image row i / w counts from the top; grid rows count from the bottom.
        grid.set((i % w) as i64, (h - 1 - i / w) as i64, class.unwrap_or(!opts.unknown_as_free));
    }
    let [free_cells, occupied_cells, unknown_cells] = counts;
    let (yaw, image) = (meta.origin[2], meta.image.clone());
    Ok(RosMap { grid, yaw, unknown_cells, occupied_cells, free_cells, image })
}

/// Convenience: YAML text + image bytes.
pub fn load_ros_map(
    yaml_text: &str,
    yaml_name: &str,
    image_bytes: &[u8],
    opts: RosMapOptions,
) -> Result<RosMap, String> {
    let meta = parse_ros_yaml(yaml_text, yaml_name)?;
    let pgm = decode_pgm(image_bytes, &meta.image)?;
    ros_map_from_parts(&meta, &pgm, opts, yaml_name)
}

/// Reads the YAML from disk and the image relative to the YAML's folder (absolute image paths allowed).
pub fn load_ros_map_file(path: &Path, opts: RosMapOptions) -> Result<RosMap, String> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{name}: cannot read: {e}"))?;
    let meta = parse_ros_yaml(&text, &name)?;
    let image = Path::new(&meta.image);
    let image_path = match path.parent() {
        Some(dir) if image.is_relative() => dir.join(image),
        _ => image.to_path_buf(),
    };
    let image_name = image_path.display().to_string();
    let bytes = std::fs::read(&image_path)
        .map_err(|e| format!("{name}: cannot read image {:?} at {image_name}: {e}", meta.image))?;
    let pgm = decode_pgm(&bytes, &image_name)?;
    ros_map_from_parts(&meta, &pgm, opts, &name)
}

/// Writes a grid back as (yaml_text, P5 pgm bytes) in trinary convention (0 occupied=black, 254 free, 205 unknown never written) with the given image file name — used by tests and for export.
pub fn encode_ros_map(grid: &Grid, image_name: &str) -> (String, Vec<u8>) {
    let (o, res) = (grid.origin(), grid.resolution());
    let yaml = format!(
        "image: {}\nmode: trinary\nresolution: {res}\norigin: [{}, {}, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        yaml_string(image_name),
        o.x,
        o.y
    );
    (yaml, encode_pgm(grid, &format!("CREATOR: avi-playground {res} m/pix")))
}

/// Some(true) occupied, Some(false) free, None unknown (the rule in the module doc).
fn classify(p: u16, maxval: u16, meta: &RosMapMeta) -> Option<bool> {
    let (p, m) = (f64::from(p), f64::from(maxval));
    let occ = match meta.mode {
        RosMapMode::Raw => {
            let percent = libm::round(p * 255.0 / m);
            if percent > 100.0 {
                return None;
            }
            percent / 100.0
        }
        _ if meta.negate => p / m,
        _ => (m - p) / m,
    };
    if occ > meta.occupied_thresh {
        Some(true)
    } else if occ < meta.free_thresh {
        Some(false)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classify_follows_map_server_rules() {
        let mut m = RosMapMeta {
            image: "m.pgm".into(),
            resolution: 1.0,
            origin: [0.0; 3],
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: RosMapMode::Trinary,
        };
        assert_eq!([0, 254, 205].map(|p| classify(p, 255, &m)), [Some(true), Some(false), None]);
        m.negate = true;
        assert_eq!([0, 254, 128].map(|p| classify(p, 255, &m)), [Some(false), Some(true), None]);
        m.mode = RosMapMode::Raw; // negate is ignored in raw mode
        let raw = [0, 19, 20, 65, 66, 100, 101, 205, 255].map(|p| classify(p, 255, &m));
        assert_eq!(raw, [Some(false), Some(false), None, None, Some(true), Some(true), None, None, None]);
    }
}
