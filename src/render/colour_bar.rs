//! `[render] colour_bar`: the single-field colour map drawn on the right of a frame, with the
//! field's name, unit and range, so a frame says what its colours mean.

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::render::colormap::field_colour;
use crate::scene::RenderSettings;

/// Draws the bar into `rgba` (tight RGBA8 rows, `width` x `height`).
pub fn draw(rgba: &mut [u8], width: u32, height: u32, settings: &RenderSettings) -> Result<()> {
    crate::plot::register_font();
    let mut rgb: Vec<u8> = rgba
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        draw_bar(&root, width, height, settings)
            .map_err(|e| Error::Internal(format!("drawing the colour bar failed: {e}")))?;
        root.present()
            .map_err(|e| Error::Internal(format!("drawing the colour bar failed: {e}")))?;
    }
    for (pixel, c) in rgba.chunks_exact_mut(4).zip(rgb.chunks_exact(3)) {
        pixel[..3].copy_from_slice(c);
    }
    Ok(())
}

/// The bar's place: (left, top, right, bottom) in pixels.
pub fn bar_rectangle(width: u32, height: u32) -> (i32, i32, i32, i32) {
    let bar = (width as i32 / 40).max(6);
    let right = width as i32 - (width as i32 / 12).max(30);
    (
        right - bar,
        (height as f32 * 0.2) as i32,
        right,
        (height as f32 * 0.8) as i32,
    )
}

fn draw_bar(
    root: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
    width: u32,
    height: u32,
    settings: &RenderSettings,
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    let (left, top, right, bottom) = bar_rectangle(width, height);
    let (lo, hi) = settings.range;
    for y in top..bottom {
        // The top row is the high end.
        let value = hi - (hi - lo) * (y - top) as f32 / (bottom - top - 1).max(1) as f32;
        let c = field_colour(value, settings.range).map(|v| (v * 255.0).round() as u8);
        root.draw(&Rectangle::new(
            [(left, y), (right, y + 1)],
            RGBColor(c[0], c[1], c[2]).filled(),
        ))?;
    }
    let size = (height as f64 / 28.0).clamp(9.0, 18.0);
    let text = ("sans-serif", size)
        .into_font()
        .color(&RGBColor(225, 225, 230));
    let label = |v: f32| {
        if v.abs() >= 1e4 || (v != 0.0 && v.abs() < 1e-2) {
            format!("{v:.2e}")
        } else {
            format!("{v:.4}")
        }
    };
    let line = size as i32 + 2;
    root.draw(&Text::new(
        format!(
            "{} ({})",
            settings.colour_by.name(),
            settings.colour_by.unit()
        ),
        (left - 2 * line, top - 2 * line),
        text.clone(),
    ))?;
    root.draw(&Text::new(label(hi), (left, top - line), text.clone()))?;
    root.draw(&Text::new(label(lo), (left, bottom + 2), text))?;
    Ok(())
}
