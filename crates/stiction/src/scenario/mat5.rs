//! The level-5 MAT-file format (MathWorks, "MAT-File Format", the `-v6` and default `-v7`
//! files), read into its variables: name, dimensions, class, and for the numeric classes the
//! values as `f64` (column-major).
//!
//! Why our own and not the `matfile` crate: `matfile` 0.5 refuses a whole file as soon as it
//! holds one `int32` variable (it maps the int32 class to the uint32 data type), and it drops
//! char, cell and struct variables without a word, so an error could not say that `name` is a
//! char array. The format is a sequence of tagged elements; this reader is ~150 lines, and the
//! compressed elements are inflated by `flate2`.

use std::io::Read;

/// Largest inflated size of one compressed variable [bytes] (a guard against zip bombs).
const MAX_INFLATED: u64 = 2 << 30;

/// A variable's class (`mxCLASS`), named as MATLAB names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// `double`, `single`, the integer classes and `logical`.
    Numeric(&'static str),
    /// Anything else (`char`, `cell`, `struct`, `object`, `sparse`, or unknown).
    Other(&'static str),
}

/// One variable of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Its dimensions (`[rows, columns]` for a matrix).
    pub dims: Vec<usize>,
    /// Its class.
    pub class: Class,
    /// The real part, column-major, for a numeric class.
    pub real: Vec<f64>,
    /// Whether it has an imaginary part.
    pub complex: bool,
}

fn class(code: u8) -> Class {
    match code {
        6 => Class::Numeric("double"),
        7 => Class::Numeric("single"),
        8 => Class::Numeric("int8"),
        9 => Class::Numeric("uint8"),
        10 => Class::Numeric("int16"),
        11 => Class::Numeric("uint16"),
        12 => Class::Numeric("int32"),
        13 => Class::Numeric("uint32"),
        14 => Class::Numeric("int64"),
        15 => Class::Numeric("uint64"),
        1 => Class::Other("cell"),
        2 => Class::Other("struct"),
        3 => Class::Other("object"),
        4 => Class::Other("char"),
        5 => Class::Other("sparse"),
        _ => Class::Other("of an unknown class"),
    }
}

/// A cursor over a byte slice in the file's byte order.
struct Bytes<'a> {
    b: &'a [u8],
    at: usize,
    little: bool,
}

impl<'a> Bytes<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end =
            self.at.checked_add(n).filter(|&e| e <= self.b.len()).ok_or("the file ends inside an element")?;
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u32(&mut self) -> Result<u32, String> {
        let s: [u8; 4] = self.take(4)?.try_into().map_err(|_| "short")?;
        Ok(if self.little { u32::from_le_bytes(s) } else { u32::from_be_bytes(s) })
    }
    /// An element's tag: its data type, and its data (the small format packs up to 4 bytes
    /// into the tag); the cursor moves past the padding to the next 8-byte boundary.
    fn element(&mut self) -> Result<(u32, &'a [u8]), String> {
        let first = self.u32()?;
        if first >> 16 != 0 {
            let (ty, n) = (first & 0xffff, (first >> 16) as usize);
            let d = self.take(4)?;
            return Ok((ty, &d[..n.min(4)]));
        }
        let n = self.u32()? as usize;
        let d = self.take(n)?;
        // compressed elements are not padded
        if first != 15 {
            let pad = (8 - n % 8) % 8;
            self.take(pad.min(self.b.len() - self.at))?;
        }
        Ok((first, d))
    }
}

/// Numbers of data type `ty` as `f64`.
fn numbers(ty: u32, d: &[u8], little: bool) -> Result<Vec<f64>, String> {
    macro_rules! conv {
        ($t:ty, $n:expr) => {
            d.chunks_exact($n)
                .map(|c| {
                    let a: [u8; $n] = c.try_into().unwrap();
                    (if little { <$t>::from_le_bytes(a) } else { <$t>::from_be_bytes(a) }) as f64
                })
                .collect()
        };
    }
    Ok(match ty {
        1 => d.iter().map(|&v| f64::from(v as i8)).collect(),
        2 => d.iter().map(|&v| f64::from(v)).collect(),
        3 => conv!(i16, 2),
        4 => conv!(u16, 2),
        5 => conv!(i32, 4),
        6 => conv!(u32, 4),
        7 => conv!(f32, 4),
        9 => conv!(f64, 8),
        12 => conv!(i64, 8),
        13 => conv!(u64, 8),
        other => return Err(format!("a numeric part of data type {other}")),
    })
}

/// One `miMATRIX` element's variable.
fn matrix(d: &[u8], little: bool) -> Result<Variable, String> {
    let mut s = Bytes { b: d, at: 0, little };
    let (_, flags) = s.element()?;
    let word = Bytes { b: flags, at: 0, little }.u32()?;
    let cls = class((word & 0xff) as u8);
    let complex = word & 0x800 != 0;
    let (_, dims) = s.element()?;
    // the dimensions are an miINT32 element
    let dims: Vec<usize> = numbers(5, dims, little)?.into_iter().map(|d| d.max(0.0) as usize).collect();
    let (_, name) = s.element()?;
    let name = String::from_utf8_lossy(name).trim_end_matches('\0').to_string();
    let real = match cls {
        Class::Numeric(_) => {
            let (ty, re) = s.element()?;
            let v = numbers(ty, re, little).map_err(|e| format!("variable `{name}`: {e}"))?;
            let n: usize = dims.iter().product();
            if v.len() != n {
                return Err(format!("variable `{name}` has {} values for dimensions {dims:?}", v.len()));
            }
            v
        }
        Class::Other(_) => Vec::new(),
    };
    Ok(Variable { name, dims, class: cls, real, complex })
}

/// Every variable of a level-5 MAT file, in file order.
pub fn read(bytes: &[u8]) -> Result<Vec<Variable>, String> {
    if bytes.len() < 128 {
        return Err("shorter than the 128-byte header".into());
    }
    let little = match &bytes[126..128] {
        b"IM" => true,
        b"MI" => false,
        _ => return Err("no MAT-file header (the endian indicator `MI` at byte 126)".into()),
    };
    let mut s = Bytes { b: bytes, at: 128, little };
    let mut out = Vec::new();
    while s.at < bytes.len() {
        let (ty, d) = s.element()?;
        match ty {
            14 if !d.is_empty() => out.push(matrix(d, little)?),
            15 => {
                let mut inflated = Vec::new();
                flate2::read::ZlibDecoder::new(d)
                    .take(MAX_INFLATED)
                    .read_to_end(&mut inflated)
                    .map_err(|e| format!("a compressed variable does not inflate: {e}"))?;
                let mut inner = Bytes { b: &inflated, at: 0, little };
                let (ty, d) = inner.element()?;
                if ty == 14 && !d.is_empty() {
                    out.push(matrix(d, little)?);
                }
            }
            _ => {}
        }
    }
    Ok(out)
}
