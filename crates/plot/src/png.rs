//! SVG → PNG with resvg, so every plot has a raster copy that any viewer shows alike.
//!
//! Text needs a font. The renderer embeds DejaVu Sans (Bitstream Vera licence, see
//! `crates/plot/assets/fonts/LICENSE`) and makes it the `sans-serif` family that every plot names, so a
//! fresh machine without fonts renders the same labels as a desktop. System fonts are loaded as
//! well, but only as fallbacks for characters DejaVu Sans lacks: a system copy of DejaVu Sans
//! (possibly another version) is dropped so that the embedded one always wins.

use crate::PlotError;
use resvg::tiny_skia;
use resvg::usvg::{self, fontdb};
use std::sync::{Arc, OnceLock};

/// The embedded font's family name (what `crates/plot/assets/fonts/DejaVuSans.ttf` declares).
pub const FONT_FAMILY: &str = "DejaVu Sans";

static FONT_BYTES: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// The font database: system fonts without their DejaVu Sans, then the embedded DejaVu Sans as
/// `sans-serif` (built once per process).
fn fonts() -> Arc<fontdb::Database> {
    static DB: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = fontdb::Database::new();
        db.load_system_fonts();
        let shadowed: Vec<fontdb::ID> = db
            .faces()
            .filter(|f| f.families.iter().any(|(name, _)| name == FONT_FAMILY))
            .map(|f| f.id)
            .collect();
        for id in shadowed {
            db.remove_face(id);
        }
        db.load_font_data(FONT_BYTES.to_vec());
        db.set_sans_serif_family(FONT_FAMILY);
        Arc::new(db)
    })
    .clone()
}

/// Whether the embedded font is in the database (false would mean a broken font file: every
/// label would silently vanish from the PNGs).
pub fn embedded_font_loaded() -> bool {
    fonts()
        .faces()
        .any(|f| f.families.iter().any(|(name, _)| name == FONT_FAMILY))
}

/// Renders SVG text to PNG bytes at its own size (1 SVG px = 1 PNG px).
pub fn svg_to_png(svg: &str) -> Result<Vec<u8>, PlotError> {
    let failed = |stage: &'static str, e: &dyn std::fmt::Display| PlotError::Png {
        stage,
        message: e.to_string(),
    };
    let options = usvg::Options {
        font_family: FONT_FAMILY.to_string(),
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| failed("parsing the SVG", &e))?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or_else(|| {
        failed(
            "allocating",
            &format!("{} × {} px", size.width(), size.height()),
        )
    })?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| failed("encoding", &e))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The PNG decodes to the SVG's size, and a text-only picture has dark pixels: the embedded
    /// font drew the glyphs (without a font resvg silently drops text and the image stays white).
    #[test]
    fn text_renders_with_the_embedded_font() {
        assert!(embedded_font_loaded());
        let svg = r#"<svg width="120" height="40" xmlns="http://www.w3.org/2000/svg">
            <rect width="120" height="40" fill="white"/>
            <text x="5" y="30" font-family="sans-serif" font-size="24">Δε ≈ 1</text></svg>"#;
        let png = svg_to_png(svg).unwrap();
        let pixmap = tiny_skia::Pixmap::decode_png(&png).unwrap();
        assert_eq!((pixmap.width(), pixmap.height()), (120, 40));
        let dark = pixmap
            .pixels()
            .iter()
            .filter(|p| p.red() < 128 && p.green() < 128 && p.blue() < 128)
            .count();
        // Four glyphs of a 24 px font cover well over 50 pixels; a blank image has none.
        assert!(dark > 50, "only {dark} dark pixels: the text was not drawn");
    }
}
