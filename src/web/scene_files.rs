//! The handle's scene files: opening presets, scenario JSON, share links,
//! ROS map_server and Moving AI maps; the scene out as a link or JSON.

use super::convert::{self, err, to_js};
use super::handle::Playground;
use crate::formats::{presets, share};
use glam::DVec2;
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl Playground {
    /// Opens a preset by name (undoable).
    pub fn load_preset(&mut self, name: &str) -> Result<(), JsValue> {
        let sc = presets::load(name).map_err(err)?;
        self.blob = None;
        let r = self.editor.load(sc);
        self.done(r)
    }

    /// Opens scenario JSON (as exported); on error the scene is kept.
    pub fn load_json(&mut self, text: &str) -> Result<(), JsValue> {
        let sc = share::from_json(text).map_err(|e| err(format!("this file is not a valid scene: {e}")))?;
        self.blob = None;
        let r = self.editor.load(sc);
        self.done(r)
    }

    /// Opens a link fragment (`v1.…`, with or without `#`); on error the scene is kept.
    pub fn load_link(&mut self, link: &str) -> Result<(), JsValue> {
        let sc = share::decode(link).map_err(err)?;
        self.blob = None;
        let r = self.editor.load(sc);
        self.done(r)
    }

    /// Replaces the map by a ROS map_server map (YAML text and its PGM image);
    /// returns {free, occupied, unknown, unknown_as_free, yaw} about the map.
    pub fn load_ros_map(
        &mut self,
        yaml_text: &str,
        yaml_name: &str,
        image: &[u8],
        unknown_as_free: bool,
    ) -> Result<JsValue, JsValue> {
        let opts = crate::formats::ros::RosMapOptions { unknown_as_free };
        let m = crate::formats::ros::load_ros_map(yaml_text, yaml_name, image, opts).map_err(err)?;
        let summary = to_js(&convert::RosMapSummary {
            free: m.free_cells,
            occupied: m.occupied_cells,
            unknown: m.unknown_cells,
            unknown_as_free,
            yaw: m.yaw,
        })?;
        let name = yaml_name.trim_end_matches(".yaml").trim_end_matches(".yml").to_string();
        self.blob = None;
        let r = self.editor.replace_map(m.grid, &name);
        self.done(r)?;
        Ok(summary)
    }

    /// Replaces the map by a Moving AI `.map` at `resolution` m per cell.
    pub fn load_movingai(&mut self, text: &str, name: &str, resolution: f64) -> Result<(), JsValue> {
        let g = crate::formats::movingai::parse_map(text, resolution, DVec2::ZERO)
            .map_err(|e| err(format!("{name}: {e}")))?;
        self.blob = None;
        let r = self.editor.replace_map(g, name.trim_end_matches(".map"));
        self.done(r)
    }

    /// The scene as a link fragment (no `#`).
    pub fn link(&self) -> String {
        share::encode(self.editor.scenario())
    }

    /// Links up to this length are comfortable to share.
    pub fn comfortable_link_chars() -> usize {
        share::COMFORTABLE_LINK_CHARS
    }

    /// The scene as self-contained scenario JSON (for export).
    pub fn to_json(&self) -> String {
        self.editor.scenario().to_json()
    }
}
