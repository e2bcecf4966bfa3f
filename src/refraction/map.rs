//! PNG map of depth with wave height and orthogonals.
//!
//! Two panels: depth (blues, land in sand, no-data grey) and wave height (a dark-to-yellow
//! ramp, breaking nodes in red), each with the orthogonals and the peak. Text uses the
//! bundled DejaVu Sans (assets/DejaVuSans.ttf, Bitstream Vera licence in
//! assets/DejaVuSans-LICENSE.txt). The image is drawn in memory and written atomically as a
//! PNG (stored deflate blocks: no compression crate needed).

use std::sync::Once;

use plotters::prelude::*;

use super::{Orthogonal, Peak, RefractionError, RefractionField};

static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn register_font() {
    REGISTER.call_once(|| {
        // The bundled font is a valid TrueType file; a failure leaves text unrendered.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

fn lerp(a: (u8, u8, u8), b: (u8, u8, u8), t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let f = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * t).round() as u8;
    RGBColor(f(a.0, b.0), f(a.1, b.1), f(a.2, b.2))
}

fn ramp(stops: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let i = (t.floor() as usize).min(stops.len() - 2);
    lerp(stops[i], stops[i + 1], t - i as f64)
}

const BLUES: [(u8, u8, u8); 3] = [(198, 219, 239), (66, 146, 198), (8, 48, 107)];
const HEAT: [(u8, u8, u8); 4] = [(20, 20, 60), (40, 110, 140), (110, 190, 90), (250, 230, 40)];
const LAND: RGBColor = RGBColor(222, 200, 150);
const NODATA: RGBColor = RGBColor(170, 170, 170);

/// Render the map as PNG bytes (width x height pixels).
pub fn render_map_png(
    field: &RefractionField,
    orthogonals: &[&Orthogonal],
    peak: Option<&Peak>,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, RefractionError> {
    register_font();
    let mut buf = vec![255u8; (width * height * 3) as usize];
    draw(field, orthogonals, peak, &mut buf, width, height)
        .map_err(|e| RefractionError::failed(format!("drawing the map: {e}")))?;
    Ok(encode_png(&buf, width, height))
}

/// Write the map to `path` atomically.
pub fn write_map(
    path: &std::path::Path,
    field: &RefractionField,
    orthogonals: &[&Orthogonal],
    peak: Option<&Peak>,
) -> Result<(), RefractionError> {
    let png = render_map_png(field, orthogonals, peak, 1400, 640)?;
    crate::output::write_atomic(path, &png)?;
    Ok(())
}

fn draw(
    field: &RefractionField,
    orthogonals: &[&Orthogonal],
    peak: Option<&Peak>,
    buf: &mut [u8],
    width: u32,
    height: u32,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::with_buffer(buf, (width, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let s = field.spec;
    let (x0, y0) = (s.x0_m - 0.5 * s.dx_m, s.y0_m - 0.5 * s.dy_m);
    let (x1, y1) = (
        s.x0_m + (s.nx as f64 - 0.5) * s.dx_m,
        s.y0_m + (s.ny as f64 - 0.5) * s.dy_m,
    );
    let dmax = field
        .depth_m
        .iter()
        .zip(field.wet.iter())
        .filter(|(_, w)| **w)
        .map(|(d, _)| *d)
        .fold(0.0f64, f64::max)
        .max(1e-6);
    let hmax = field
        .wave_height_m
        .iter()
        .filter(|h| h.is_finite())
        .fold(0.0f64, |a, &b| a.max(b))
        .max(1e-6);
    let sw = field.swell;
    let panels = root.split_evenly((1, 2));
    for (p, area) in panels.iter().enumerate() {
        let title = if p == 0 {
            format!("depth (0 - {dmax:.1} m), tide {:.2} m", sw.tide_m)
        } else {
            format!(
                "wave height (0 - {hmax:.2} m; red: breaking), H {:.2} m T {:.1} s from {:.0} deg",
                sw.height_m, sw.period_s, sw.direction_deg
            )
        };
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style(("sans-serif", 12))
            .draw()?;
        let cells = (0..s.ny).flat_map(|j| (0..s.nx).map(move |i| (j, i)));
        chart.draw_series(cells.map(|(j, i)| {
            let (xc, yc) = (field.x(i), field.y(j));
            let d = field.depth_m[(j, i)];
            let color = if !d.is_finite() {
                NODATA
            } else if !field.wet[(j, i)] {
                LAND
            } else if p == 0 {
                ramp(&BLUES, d / dmax)
            } else if field.breaking[(j, i)] {
                RGBColor(215, 48, 39)
            } else {
                ramp(&HEAT, field.wave_height_m[(j, i)] / hmax)
            };
            Rectangle::new(
                [
                    (xc - 0.5 * s.dx_m, yc - 0.5 * s.dy_m),
                    (xc + 0.5 * s.dx_m, yc + 0.5 * s.dy_m),
                ],
                color.filled(),
            )
        }))?;
        for o in orthogonals {
            let line_color = if p == 0 { RED } else { WHITE };
            chart.draw_series(LineSeries::new(
                o.points.iter().map(|q| (q.x_m, q.y_m)),
                line_color.stroke_width(2),
            ))?;
        }
        if let Some(pk) = peak {
            chart.draw_series(std::iter::once(Circle::new(
                (pk.x_m, pk.y_m),
                6,
                BLACK.stroke_width(2),
            )))?;
        }
    }
    root.present()?;
    Ok(())
}

/// Encode 8-bit RGB pixels as a PNG with uncompressed (stored) deflate blocks.
pub fn encode_png(rgb: &[u8], width: u32, height: u32) -> Vec<u8> {
    let row = width as usize * 3;
    let mut raw = Vec::with_capacity((row + 1) * height as usize);
    for y in 0..height as usize {
        raw.push(0); // filter: none
        raw.extend_from_slice(&rgb[y * row..(y + 1) * row]);
    }
    // zlib stream of stored blocks.
    let mut z = vec![0x78, 0x01];
    let mut chunks = raw.chunks(65535).peekable();
    while let Some(ch) = chunks.next() {
        z.push(u8::from(chunks.peek().is_none()));
        let len = ch.len() as u16;
        z.extend_from_slice(&len.to_le_bytes());
        z.extend_from_slice(&(!len).to_le_bytes());
        z.extend_from_slice(ch);
    }
    let (mut a, mut b) = (1u32, 0u32);
    for &v in &raw {
        a = (a + v as u32) % 65521;
        b = (b + a) % 65521;
    }
    z.extend_from_slice(&((b << 16) | a).to_be_bytes());

    let mut out = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&width.to_be_bytes());
    ihdr.extend_from_slice(&height.to_be_bytes());
    ihdr.extend_from_slice(&[8, 2, 0, 0, 0]);
    chunk(&mut out, b"IHDR", &ihdr);
    chunk(&mut out, b"IDAT", &z);
    chunk(&mut out, b"IEND", &[]);
    out
}

fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
    out.extend_from_slice(&(data.len() as u32).to_be_bytes());
    let start = out.len();
    out.extend_from_slice(kind);
    out.extend_from_slice(data);
    let crc = crc32(&out[start..]);
    out.extend_from_slice(&crc.to_be_bytes());
}

fn crc32(data: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in data {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_matches_the_standard_check_value() {
        // The CRC-32 (ISO-HDLC) check value of "123456789" is 0xCBF43926.
        assert_eq!(crc32(b"123456789"), 0xcbf4_3926);
    }

    #[test]
    fn png_has_signature_and_length() {
        let png = encode_png(&[255, 0, 0, 0, 255, 0], 2, 1);
        assert_eq!(&png[..8], &[0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a]);
        // 8 signature + IHDR (25) + IDAT (12 + 2 + 5 + 7 + 4) + IEND (12)
        assert_eq!(png.len(), 8 + 25 + 12 + 18 + 12);
    }
}
