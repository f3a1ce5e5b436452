//! The camera: the world point at the canvas centre and the scale (pan,
//! zoom, fit, high-DPI, the presenter zoom). Screen positions are canvas CSS
//! pixels, y down; world positions metres, y up.

use glam::DVec2;

/// Room kept free for the legend under the map when fitting, CSS px.
pub const LEGEND_PX: f64 = 46.0;
/// Margin round the map when fitting, CSS px.
pub const FIT_PAD_PX: f64 = 24.0;
/// The smallest and largest scale a zoom reaches, CSS px per metre.
pub const SCALE_LIMITS: (f64, f64) = (0.5, 2000.0);

/// The camera: the world point at the canvas centre and the scale, plus the canvas size.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// World x at the centre of the canvas, m.
    pub cx: f64,
    /// World y at the centre of the canvas, m.
    pub cy: f64,
    /// CSS pixels per metre.
    pub scale: f64,
    /// True once the user panned or zoomed (a resize then keeps the view).
    pub user_moved: bool,
    /// Canvas width, CSS px.
    pub css_w: f64,
    /// Canvas height, CSS px.
    pub css_h: f64,
    /// Device pixels per CSS pixel.
    pub dpr: f64,
    /// How much larger lines, marks and text are drawn (the presenter view's; 1 otherwise).
    pub zoom: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Camera { cx: 0.0, cy: 0.0, scale: 50.0, user_moved: false, css_w: 300.0, css_h: 150.0, dpr: 1.0, zoom: 1.0 }
    }
}

/// Largest zoom of lines and text the presenter view may ask for.
pub const MAX_PRESENTATION_ZOOM: f64 = 4.0;

impl Camera {
    /// Sets the zoom of lines and text (the presenter view's), between 1 and [`MAX_PRESENTATION_ZOOM`].
    pub fn set_zoom(&mut self, zoom: f64) -> Result<(), String> {
        if !(zoom.is_finite() && (1.0..=MAX_PRESENTATION_ZOOM).contains(&zoom)) {
            return Err(format!("presentation zoom: {zoom} is not between 1 and {MAX_PRESENTATION_ZOOM}"));
        }
        self.zoom = zoom;
        Ok(())
    }

    /// World to screen.
    pub fn to_screen(&self, p: DVec2) -> DVec2 {
        DVec2::new((p.x - self.cx) * self.scale + self.css_w / 2.0, self.css_h / 2.0 - (p.y - self.cy) * self.scale)
    }

    /// Screen to world.
    pub fn to_world(&self, s: DVec2) -> DVec2 {
        DVec2::new((s.x - self.css_w / 2.0) / self.scale + self.cx, self.cy - (s.y - self.css_h / 2.0) / self.scale)
    }

    /// The camera the renderer draws with: the same view in units `zoom`
    /// CSS px large, so that every line width, mark and font grows by `zoom`.
    pub fn drawing(&self) -> Camera {
        let z = self.zoom;
        Camera {
            scale: self.scale / z,
            css_w: self.css_w / z,
            css_h: self.css_h / z,
            dpr: self.dpr * z,
            ..self.clone()
        }
    }

    /// Shows the whole map (`origin` its bottom-left corner, `extent` its size in m) above the legend
    /// (the presenter view's has no legend).
    pub fn fit(&mut self, origin: DVec2, extent: DVec2) {
        let (w, h) = (extent.x.max(1e-6), extent.y.max(1e-6));
        self.cx = origin.x + w / 2.0;
        self.cy = origin.y + h / 2.0;
        let sx = (self.css_w - 2.0 * FIT_PAD_PX) / w;
        // The presenter view (zoom above 1) hides the page's legend: no room for it.
        let legend = if self.zoom > 1.0 { 0.0 } else { LEGEND_PX };
        let sy = (self.css_h - 2.0 * FIT_PAD_PX - legend) / h;
        self.scale = sx.min(sy).max(1e-3);
        self.cy -= legend / 2.0 / self.scale;
        self.user_moved = false;
    }

    /// Zooms by `factor` keeping the world point under (sx, sy) in place; bad input is ignored.
    pub fn zoom_at(&mut self, sx: f64, sy: f64, factor: f64) {
        if !(sx.is_finite() && sy.is_finite() && factor.is_finite() && factor > 0.0) {
            return;
        }
        let s = DVec2::new(sx, sy);
        let before = self.to_world(s);
        self.scale = (self.scale * factor).clamp(SCALE_LIMITS.0, SCALE_LIMITS.1);
        let after = self.to_world(s);
        self.cx += before.x - after.x;
        self.cy += before.y - after.y;
        self.user_moved = true;
    }

    /// Moves the view by a pointer drag of (dx, dy) CSS px; bad input is ignored.
    pub fn pan_by(&mut self, dx: f64, dy: f64) {
        if !(dx.is_finite() && dy.is_finite()) {
            return;
        }
        self.cx -= dx / self.scale;
        self.cy += dy / self.scale;
        self.user_moved = true;
    }
}

/// The camera of one view of compare's split layout: the same centre and scale over half the width.
pub fn split_camera(cam: &Camera) -> Camera {
    Camera { css_w: cam.css_w / 2.0, ..cam.clone() }
}
