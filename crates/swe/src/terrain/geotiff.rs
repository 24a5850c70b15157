//! GeoTIFF terrain: one band of integers or floats, placed by the GeoTIFF tags
//! ModelPixelScale (33550) and ModelTiepoint (33922), read with image-rs' `tiff` crate.
//!
//! The raster's first row is its northern one, as in the Esri grid. A tie point maps the
//! raster position (I, J) to the model position (X, Y); with GTRasterTypeGeoKey (1025)
//! PixelIsArea (1, the default) (I, J) = (0, 0) is the outer corner of the north-west
//! cell, with PixelIsPoint (2) its centre. Missing cells are those equal to the GDAL_NODATA
//! tag (42113), if the file has one.

use super::{TerrainError, TerrainGrid};
use std::io::Cursor;
use tiff::decoder::{Decoder, DecodingResult};
use tiff::encoder::{colortype, TiffEncoder};
use tiff::tags::Tag;
use tiff::ColorType;
use wbsph_real::Real;

/// GTRasterTypeGeoKey.
const RASTER_TYPE_KEY: u16 = 1025;

/// A decoder's error as a terrain error.
fn tiff_error(what: &str) -> impl Fn(tiff::TiffError) -> TerrainError + '_ {
    move |e| TerrainError::Tiff(format!("{what}: {e}"))
}

impl<T: Real> TerrainGrid<T> {
    /// Reads a GeoTIFF of one band (8 to 64-bit integers, or 16, 32 or 64-bit floats,
    /// uncompressed, LZW or Deflate), each value becoming `scale · v + offset` in `T`
    /// (exact: every f32, f64 and integer value is one of `T` at 53 bits or more). A float
    /// grid of the decimals of an Esri grid gives the same bits as the Esri grid in f64.
    pub fn from_geotiff(bytes: &[u8], scale: &T, offset: &T) -> Result<Self, TerrainError> {
        let mut decoder = Decoder::new(Cursor::new(bytes)).map_err(tiff_error("not a TIFF"))?;
        let (ncols, nrows) = decoder.dimensions().map_err(tiff_error("dimensions"))?;
        let (ncols, nrows) = (ncols as usize, nrows as usize);
        match decoder.colortype().map_err(tiff_error("colour type"))? {
            ColorType::Gray(_) => {}
            other => {
                return Err(TerrainError::Tiff(format!(
                    "the image is {other:?}: a terrain is one band (grey)"
                )))
            }
        }
        let tag = |decoder: &mut Decoder<Cursor<&[u8]>>, tag: Tag, name: &str, len: usize| {
            let values = decoder.get_tag_f64_vec(tag).map_err(|e| {
                TerrainError::Tiff(format!("the GeoTIFF tag {name} ({}): {e}", tag.to_u16()))
            })?;
            if values.len() < len || values.iter().take(len).any(|v| !v.is_finite()) {
                return Err(TerrainError::Tiff(format!(
                    "the GeoTIFF tag {name} ({}) = {values:?}: needs {len} finite numbers",
                    tag.to_u16()
                )));
            }
            Ok(values)
        };
        let scales = tag(&mut decoder, Tag::ModelPixelScaleTag, "ModelPixelScale", 2)?;
        let tie = tag(&mut decoder, Tag::ModelTiepointTag, "ModelTiepoint", 6)?;
        if tie.len() > 6 {
            return Err(TerrainError::Tiff(format!(
                "{} tie points: only one (with ModelPixelScale) is supported",
                tie.len() / 6
            )));
        }
        if !(scales[0] > 0.0 && scales[1] > 0.0) {
            return Err(TerrainError::Tiff(format!(
                "ModelPixelScale = ({}, {}): both spacings must be positive",
                scales[0], scales[1]
            )));
        }
        let point = raster_is_point(&mut decoder)?;
        let nodata = match decoder.get_tag_ascii_string(Tag::GdalNodata) {
            Ok(text) => {
                let text = text.trim_end_matches('\0').trim();
                let value = T::parse_decimal(text).map_err(|_| {
                    TerrainError::Tiff(format!("GDAL_NODATA = `{text}` is not a finite number"))
                })?;
                Some(value)
            }
            Err(_) => None,
        };
        let data: Vec<T> = match decoder.read_image().map_err(tiff_error("the image data"))? {
            DecodingResult::U8(v) => v.into_iter().map(|x| T::from_int(x.into())).collect(),
            DecodingResult::U16(v) => v.into_iter().map(|x| T::from_int(x.into())).collect(),
            DecodingResult::U32(v) => v.into_iter().map(|x| T::from_int(x.into())).collect(),
            DecodingResult::I8(v) => v.into_iter().map(|x| T::from_int(x.into())).collect(),
            DecodingResult::I16(v) => v.into_iter().map(|x| T::from_int(x.into())).collect(),
            DecodingResult::I32(v) => v.into_iter().map(|x| T::from_int(x.into())).collect(),
            DecodingResult::I64(v) => v.into_iter().map(T::from_int).collect(),
            DecodingResult::U64(v) => {
                let too_big = |x: u64| TerrainError::Tiff(format!("value {x} exceeds 2^63"));
                (v.into_iter())
                    .map(|x| i64::try_from(x).map(T::from_int).map_err(|_| too_big(x)))
                    .collect::<Result<_, _>>()?
            }
            DecodingResult::F16(v) => (v.into_iter())
                .map(|x| T::from_f64_rounded(x.to_f64()))
                .collect(),
            DecodingResult::F32(v) => (v.into_iter())
                .map(|x| T::from_f64_rounded(x.into()))
                .collect(),
            DecodingResult::F64(v) => v.into_iter().map(T::from_f64_rounded).collect(),
        };
        if data.len() != ncols * nrows {
            return Err(TerrainError::Size {
                found: data.len(),
                ncols,
                nrows,
                expected: ncols * nrows,
            });
        }
        let mut values = Vec::with_capacity(data.len());
        // The grid runs from the south; the raster from the north.
        for (r, row) in data.chunks(ncols).enumerate().rev() {
            for (c, v) in row.iter().enumerate() {
                if nodata.as_ref() == Some(v) {
                    values.push(None);
                } else if !v.is_finite() {
                    return Err(TerrainError::Tiff(format!(
                        "row {}, column {}: {v} is not a finite number (and not GDAL_NODATA)",
                        r + 1,
                        c + 1
                    )));
                } else {
                    values.push(Some(scale.clone() * v + offset));
                }
            }
        }
        let spacing = [scales[0], scales[1]].map(T::from_f64_rounded);
        let [i, j, x, y] = [tie[0], tie[1], tie[3], tie[4]].map(T::from_f64_rounded);
        // The centre of the south-west cell: column 0, row nrows − 1 from the north.
        let half = T::from_ratio(1, 2);
        let (column, row) = if point {
            (-i, T::from_int(nrows as i64 - 1) - j)
        } else {
            (half.clone() - i, T::from_int(nrows as i64 - 1) - j + half)
        };
        let origin = [x + column * &spacing[0], y - row * &spacing[1]];
        Ok(Self {
            ncols,
            nrows,
            origin,
            spacing,
            values,
        })
    }

    /// The grid as a GeoTIFF of one f64 band (uncompressed; PixelIsArea, the tie point at
    /// the north-west corner; missing cells as GDAL_NODATA −9999 unless a value is −9999).
    /// Values are rounded to f64.
    pub fn to_geotiff(&self) -> Result<Vec<u8>, TerrainError> {
        let missing = -9999.0;
        let values: Vec<f64> = (0..self.nrows)
            .rev()
            .flat_map(|r| (0..self.ncols).map(move |c| (r, c)))
            .map(|(r, c)| {
                self.values[r * self.ncols + c]
                    .as_ref()
                    .map_or(missing, |v| v.as_f64())
            })
            .collect();
        let holes = self.values.iter().any(Option::is_none);
        if holes && self.values.iter().flatten().any(|v| v.as_f64() == missing) {
            return Err(TerrainError::Tiff(
                "a value is −9999, the NODATA marker of the written file".to_owned(),
            ));
        }
        let [sx, sy] = [self.spacing[0].as_f64(), self.spacing[1].as_f64()];
        let west = self.origin[0].as_f64() - sx / 2.0;
        let north = self.origin[1].as_f64() + (self.nrows as f64 - 0.5) * sy;
        let mut bytes = Vec::new();
        let write = |bytes: &mut Vec<u8>| -> tiff::TiffResult<()> {
            let mut encoder = TiffEncoder::new(Cursor::new(bytes))?;
            let mut image = encoder
                .new_image::<colortype::Gray64Float>(self.ncols as u32, self.nrows as u32)?;
            let dir = image.encoder();
            dir.write_tag(Tag::ModelPixelScaleTag, &[sx, sy, 0.0][..])?;
            dir.write_tag(
                Tag::ModelTiepointTag,
                &[0.0, 0.0, 0.0, west, north, 0.0][..],
            )?;
            // Version 1.1.0, one key: GTRasterTypeGeoKey = PixelIsArea.
            let keys: [u16; 8] = [1, 1, 0, 1, RASTER_TYPE_KEY, 0, 1, 1];
            dir.write_tag(Tag::GeoKeyDirectoryTag, &keys[..])?;
            if holes {
                dir.write_tag(Tag::GdalNodata, "-9999")?;
            }
            image.write_data(&values)
        };
        write(&mut bytes).map_err(tiff_error("writing"))?;
        Ok(bytes)
    }
}

/// Whether GTRasterTypeGeoKey says PixelIsPoint (2); PixelIsArea (1) if absent.
fn raster_is_point(decoder: &mut Decoder<Cursor<&[u8]>>) -> Result<bool, TerrainError> {
    let Ok(keys) = decoder.get_tag_u16_vec(Tag::GeoKeyDirectoryTag) else {
        return Ok(false);
    };
    // Header (version, revision, minor, count), then (key, location, count, value) each.
    for entry in keys.get(4..).unwrap_or(&[]).chunks_exact(4) {
        if entry[0] == RASTER_TYPE_KEY && entry[1] == 0 {
            return match entry[3] {
                1 => Ok(false),
                2 => Ok(true),
                other => Err(TerrainError::Tiff(format!(
                    "GTRasterTypeGeoKey = {other}: expected 1 (PixelIsArea) or 2 (PixelIsPoint)"
                ))),
            };
        }
    }
    Ok(false)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;
    #[cfg(feature = "mpfr")]
    use wbsph_real::Quad;

    const VALLEY_ASC: &str = include_str!("../../../../data/cases/terrain/valley.asc");
    const VALLEY_TIF: &[u8] = include_bytes!("../../../../data/cases/terrain/valley.tif");

    /// The shipped valley.tif holds valley.asc's numbers: in f64 the two give the same grid
    /// bit for bit (the .asc decimals parsed to f64 are the .tif's f64 values), hence the
    /// same bottom at every particle.
    #[test]
    fn valley_asc_and_tif_are_the_same_bits_in_f64() {
        let (one, zero) = (1.0, 0.0);
        let asc = TerrainGrid::<f64>::from_esri_ascii(VALLEY_ASC, &one, &zero).unwrap();
        let tif = TerrainGrid::<f64>::from_geotiff(VALLEY_TIF, &one, &zero).unwrap();
        assert_eq!(asc, tif);
        let p = Vector2::new(3.3, 7.1);
        assert_eq!(
            asc.elevation(&p).unwrap().to_bits(),
            tif.elevation(&p).unwrap().to_bits()
        );
        // With a scale and an offset too.
        let (s, o) = (-1.0, 0.25);
        let asc = TerrainGrid::<f64>::from_esri_ascii(VALLEY_ASC, &s, &o).unwrap();
        assert_eq!(asc, TerrainGrid::from_geotiff(VALLEY_TIF, &s, &o).unwrap());
    }

    #[cfg(feature = "mpfr")]
    /// At 113 bits the .asc's decimals are parsed at 113 bits and the .tif's values are
    /// f64: they agree to f64's rounding, and the placement (dyadic numbers) exactly.
    #[test]
    fn valley_at_113_bits_agrees_to_f64_rounding() {
        let (one, zero) = (Quad::from_int(1), Quad::from_int(0));
        let asc = TerrainGrid::<Quad>::from_esri_ascii(VALLEY_ASC, &one, &zero).unwrap();
        let tif = TerrainGrid::<Quad>::from_geotiff(VALLEY_TIF, &one, &zero).unwrap();
        assert_eq!((asc.size(), asc.extent()), (tif.size(), tif.extent()));
        for (a, b) in asc.values.iter().zip(&tif.values) {
            let (a, b) = (a.clone().unwrap(), b.clone().unwrap());
            assert!((a.clone() - &b).abs() <= a.abs() * Quad::from_f64_rounded(f64::EPSILON));
        }
    }

    /// Write, read: the same grid, NODATA cells included; PixelIsPoint moves the grid by
    /// half a cell.
    #[test]
    fn round_trip_with_holes_and_the_raster_type() {
        let text = "ncols 3\nnrows 2\nxllcorner -1\nyllcenter 2\ncellsize 0.5\nNODATA_value -1\n1 -1 3\n4 5 6.5\n";
        let (one, zero) = (1.0, 0.0);
        let grid = TerrainGrid::<f64>::from_esri_ascii(text, &one, &zero).unwrap();
        let bytes = grid.to_geotiff().unwrap();
        assert_eq!(
            TerrainGrid::from_geotiff(&bytes, &one, &zero).unwrap(),
            grid
        );
        // The same file marked PixelIsPoint: the tie point is then a cell's centre.
        let mut point = Vec::new();
        {
            let mut encoder = TiffEncoder::new(Cursor::new(&mut point)).unwrap();
            let mut image = encoder.new_image::<colortype::Gray32Float>(1, 1).unwrap();
            let dir = image.encoder();
            dir.write_tag(Tag::ModelPixelScaleTag, &[2.0, 2.0, 0.0][..])
                .unwrap();
            dir.write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, 10.0, 20.0, 0.0][..])
                .unwrap();
            dir.write_tag(Tag::GeoKeyDirectoryTag, &[1u16, 1, 0, 1, 1025, 0, 1, 2][..])
                .unwrap();
            image.write_data(&[7.0f32]).unwrap();
        }
        let grid = TerrainGrid::<f64>::from_geotiff(&point, &one, &zero).unwrap();
        assert_eq!(grid.extent(), ([9.0, 19.0], [11.0, 21.0]));
        assert_eq!(grid.elevation(&Vector2::new(10.0, 20.0)).unwrap(), 7.0);
    }

    /// Bad files are named errors, never panics.
    #[test]
    fn bad_geotiffs_are_named_errors() {
        let (one, zero) = (1.0, 0.0);
        let read = |bytes: &[u8]| TerrainGrid::<f64>::from_geotiff(bytes, &one, &zero);
        let err = read(b"not a tiff at all").unwrap_err().to_string();
        assert!(err.starts_with("not a TIFF"), "{err}");
        let image = |tags: bool, rgb: bool, value: f32| {
            let mut bytes = Vec::new();
            let mut encoder = TiffEncoder::new(Cursor::new(&mut bytes)).unwrap();
            if rgb {
                let mut image = encoder.new_image::<colortype::RGB8>(1, 1).unwrap();
                if tags {
                    image
                        .encoder()
                        .write_tag(Tag::ModelPixelScaleTag, &[1.0, 1.0, 0.0][..])
                        .unwrap();
                }
                image.write_data(&[1, 2, 3]).unwrap();
            } else {
                let mut image = encoder.new_image::<colortype::Gray32Float>(1, 1).unwrap();
                if tags {
                    let dir = image.encoder();
                    dir.write_tag(Tag::ModelPixelScaleTag, &[1.0, 1.0, 0.0][..])
                        .unwrap();
                    dir.write_tag(Tag::ModelTiepointTag, &[0.0; 6][..]).unwrap();
                }
                image.write_data(&[value]).unwrap();
            }
            bytes
        };
        let err = read(&image(true, true, 0.0)).unwrap_err().to_string();
        assert!(err.contains("one band"), "{err}");
        let err = read(&image(false, false, 0.0)).unwrap_err().to_string();
        assert!(err.contains("ModelPixelScale (33550)"), "{err}");
        let err = read(&image(true, false, f32::NAN)).unwrap_err().to_string();
        assert!(
            err.contains("row 1, column 1") && err.contains("NaN"),
            "{err}"
        );
        // A truncated file.
        let whole = image(true, false, 1.0);
        for cut in [8, whole.len() / 2, whole.len() - 3] {
            assert!(read(&whole[..cut]).is_err(), "cut at {cut}");
        }
    }

    /// A fuzz of 3000 mutated GeoTIFFs from a fixed seed (bytes replaced, deleted or the
    /// file cut): reading and interpolating never panic; some mutations still read.
    #[test]
    fn mutated_geotiffs_never_panic() {
        let mut next = super::super::tests::xorshift(0x2545_f491_4f6c_dd1d);
        let (mut read, mut failed) = (0, 0);
        for _ in 0..3000 {
            let mut bytes = VALLEY_TIF.to_vec();
            for _ in 0..1 + next() % 4 {
                let at = (next() as usize) % bytes.len();
                match next() % 4 {
                    0 => bytes[at] = next() as u8,
                    1 => bytes[at] ^= 1 << (next() % 8),
                    2 => {
                        bytes.remove(at);
                    }
                    _ => bytes.truncate(at.max(1)),
                }
            }
            match TerrainGrid::<f64>::from_geotiff(&bytes, &1.0, &0.0) {
                Ok(grid) => {
                    read += 1;
                    let (low, high) = grid.extent();
                    let _ = grid.elevation(&Vector2::new(low[0], low[1]));
                    let _ = grid.elevation(&Vector2::new(high[0], high[1]));
                    let _ = grid.elevation(&Vector2::new(5.0, 5.0));
                }
                Err(_) => failed += 1,
            }
        }
        assert!(read > 0 && failed > 0, "{read} read, {failed} refused");
    }

    /// Writes data/cases/terrain/valley.tif from valley.asc (run once by hand:
    /// `cargo test -p wbsph-swe --release write_valley_geotiff -- --ignored`).
    #[test]
    #[ignore = "regenerates a shipped file"]
    fn write_valley_geotiff() {
        let grid = TerrainGrid::<f64>::from_esri_ascii(VALLEY_ASC, &1.0, &0.0).unwrap();
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/cases/terrain/valley.tif"
        );
        std::fs::write(path, grid.to_geotiff().unwrap()).unwrap();
    }
}
