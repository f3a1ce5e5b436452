//! A scenario's map: inline rows, a Moving AI `.map` file or a ROS map
//! (`.yaml` and its image), read through a [`FileSource`].

use super::MapSpec;
use crate::error::FieldError;
use crate::sim::grid::Grid;
use glam::DVec2;

/// Reads files a scenario refers to (relative names), for `map.file`.
pub trait FileSource {
    /// The bytes of `name`, or a readable error.
    fn read(&self, name: &str) -> Result<Vec<u8>, String>;
}

/// A source that has no files (for scenarios with inline maps).
pub struct NoFiles;
impl FileSource for NoFiles {
    fn read(&self, name: &str) -> Result<Vec<u8>, String> {
        Err(format!("map.file: cannot open {name:?} here (no file access); inline the map as rows"))
    }
}

/// Files relative to a folder on disk.
pub struct DirSource(pub std::path::PathBuf);
impl FileSource for DirSource {
    fn read(&self, name: &str) -> Result<Vec<u8>, String> {
        let p = self.0.join(name);
        std::fs::read(&p).map_err(|e| format!("{}: {e}", p.display()))
    }
}

/// Loads the map of a scenario's `map` spec. The error names the field
/// (`map.rows: row 1 has 2 cells, ...`), or is the file source's or the map
/// reader's own message (which names the file).
pub fn load_map(spec: &MapSpec, files: &dyn FileSource) -> Result<Grid, FieldError> {
    let res = spec.resolution.unwrap_or(0.05);
    let org = spec.origin.unwrap_or([0.0, 0.0]);
    if !org.iter().all(|x| x.is_finite()) {
        return Err(FieldError::new("map.origin", "must be two finite numbers"));
    }
    let origin = DVec2::new(org[0], org[1]);
    if !(res.is_finite() && res > 0.0) {
        return Err(FieldError::new("map.resolution", format!("{res} must be a positive number of metres per cell")));
    }
    match (&spec.rows, &spec.file) {
        (Some(_), Some(_)) => Err(FieldError::new("map", "give either `rows` or `file`, not both")),
        (None, None) => Err(FieldError::new("map", "needs `rows` (inline) or `file`")),
        (Some(rows), None) => {
            Grid::from_rows(rows, res, origin).map_err(|e| FieldError::new("map.rows", e.to_string()))
        }
        (None, Some(name)) => {
            let lower = name.to_ascii_lowercase();
            if lower.ends_with(".yaml") || lower.ends_with(".yml") {
                if spec.resolution.is_some() || spec.origin.is_some() {
                    return Err(FieldError::new(
                        "map",
                        "a ROS map gives its own resolution and origin; remove map.resolution and map.origin",
                    ));
                }
                load_ros(name, spec.unknown_as_free, files)
            } else {
                let text = read_text(name, files)?;
                // The reader's message names the file after the field, as `map.file NAME: ...`.
                crate::formats::movingai::parse_map(&text, res, origin)
                    .map_err(|e| FieldError::whole(format!("map.file {name}: {e}")))
            }
        }
    }
}

/// The text of map file `name`.
fn read_text(name: &str, files: &dyn FileSource) -> Result<String, FieldError> {
    let bytes = files.read(name).map_err(FieldError::whole)?;
    String::from_utf8(bytes).map_err(|_| FieldError::new("map.file", format!("{name} is not UTF-8 text")))
}

/// The ROS map `name` (its `.yaml`) and the image it names, beside it. The
/// readers' messages name the file.
fn load_ros(name: &str, unknown_as_free: bool, files: &dyn FileSource) -> Result<Grid, FieldError> {
    let yaml = read_text(name, files)?;
    let meta = crate::formats::ros::parse_ros_yaml(&yaml, name).map_err(FieldError::whole)?;
    let dir = std::path::Path::new(name).parent().map(|p| p.to_path_buf()).unwrap_or_default();
    let img_name = dir.join(&meta.image);
    let img = files.read(&img_name.to_string_lossy()).map_err(FieldError::whole)?;
    let pgm = crate::formats::ros::decode_pgm(&img, &meta.image).map_err(FieldError::whole)?;
    let opts = crate::formats::ros::RosMapOptions { unknown_as_free };
    let map = crate::formats::ros::ros_map_from_parts(&meta, &pgm, opts, name).map_err(FieldError::whole)?;
    Ok(map.grid)
}
