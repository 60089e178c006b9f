//! The point markers of the charts: one shape per culling strategy, as a
//! plotters element ([`MarkerElement`]) that draws the same at a data point
//! and in a legend, whatever the shape.

use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendCoord, DrawingErrorKind};

/// Half the width of a marker, in pixels.
pub(super) const MARKER_PX: i32 = 6;

/// Marker shapes, one per culling strategy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Marker {
    Circle,
    Triangle,
    Square,
    Diamond,
    Cross,
}

impl Marker {
    /// naive: circle, tiled: triangle, tiled-2.5d and the IBL filtered
    /// path: diamond, auto and the IBL prefiltered path: square, anything
    /// else (forward, the IBL reference): cross.
    pub(super) fn of_culling(culling: &str) -> Marker {
        match culling {
            "naive" => Marker::Circle,
            "tiled" => Marker::Triangle,
            "tiled-2.5d" | "filtered" => Marker::Diamond,
            "auto" | "prefiltered" => Marker::Square,
            _ => Marker::Cross,
        }
    }
}

/// A [`Marker`] at `at`, in the coordinates of the series it is drawn in.
pub(super) struct MarkerElement<C> {
    at: C,
    shape: Marker,
    style: ShapeStyle,
}

impl<C> MarkerElement<C> {
    pub(super) fn new(at: C, shape: Marker, style: ShapeStyle) -> Self {
        MarkerElement { at, shape, style }
    }
}

impl<'a, C: 'a> PointCollection<'a, C> for &'a MarkerElement<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for MarkerElement<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = points.next() else {
            return Ok(());
        };
        let r = MARKER_PX;
        let style = &self.style;
        match self.shape {
            Marker::Circle => backend.draw_circle((x, y), r.unsigned_abs(), style, style.filled),
            Marker::Square => {
                backend.draw_rect((x - r, y - r), (x + r, y + r), style, style.filled)
            }
            Marker::Triangle => {
                // Pointing up, its centroid on the point; a little larger
                // than the others so the areas look alike.
                let size = f64::from(r + 1);
                let corners = [-90.0f64, 30.0, 150.0].map(|degrees| {
                    let (sin, cos) = degrees.to_radians().sin_cos();
                    (
                        x + (cos * size).round() as i32,
                        y + (sin * size).round() as i32,
                    )
                });
                if style.filled {
                    backend.fill_polygon(corners, style)
                } else {
                    backend.draw_path(corners.into_iter().chain([corners[0]]), style)
                }
            }
            Marker::Diamond => {
                let corners = [
                    (x, y - r - 1),
                    (x + r + 1, y),
                    (x, y + r + 1),
                    (x - r - 1, y),
                ];
                if style.filled {
                    backend.fill_polygon(corners, style)
                } else {
                    backend.draw_path(corners.into_iter().chain([corners[0]]), style)
                }
            }
            Marker::Cross => {
                backend.draw_line((x - r, y - r), (x + r, y + r), style)?;
                backend.draw_line((x - r, y + r), (x + r, y - r), style)
            }
        }
    }
}
