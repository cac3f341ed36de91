//! A small C3D writer for synthetic test files, written from the user guide and sharing no code with the
//! reader: its number encoders are its own (the VAX one by arithmetic, not by bit tricks), so a round trip
//! checks the reader against a second reading of the specification.

use crate::Processor;

/// A parameter value as the writer stores it.
#[derive(Clone, Debug)]
pub enum PValue {
    Ints(Vec<i16>),
    Floats(Vec<f32>),
    /// One-dimensional text.
    Text(String),
    /// A 2-D char array, each string padded with spaces to the longest.
    Strings(Vec<String>),
    /// Bytes as given, with the dimensions as given, so dimensions and data may disagree.
    Raw {
        kind: i8,
        dims: Vec<u8>,
        data: Vec<u8>,
    },
}

#[derive(Clone, Debug)]
pub struct Param {
    pub group: String,
    pub name: String,
    pub value: PValue,
}

pub fn param(group: &str, name: &str, value: PValue) -> Param {
    Param {
        group: group.into(),
        name: name.into(),
        value,
    }
}

/// One point sample: coordinates in file units and the residual word's value (-1 for invalid).
pub type Sample = [f32; 4];

#[derive(Clone, Debug)]
pub struct Writer {
    pub processor: Processor,
    /// Positive: int16 storage with this scale. Negative: float storage.
    pub scale: f32,
    pub rate: f32,
    pub labels: Vec<String>,
    /// `frames[f][p]`.
    pub frames: Vec<Vec<Sample>>,
    pub analog_channels: usize,
    pub analog_per_frame: usize,
    /// `analog[f]`: `analog_per_frame × analog_channels` raw values, sample-major.
    pub analog: Vec<Vec<f32>>,
    /// Header words 4 and 5; by default 1 and the number of frames.
    pub header_range: Option<(u16, u16)>,
    /// `POINT:FRAMES`; by default the number of frames as int16. `None` inside: not written.
    pub point_frames: Option<Option<PValue>>,
    /// Written after the default parameters; one with a default's group and name replaces it.
    pub extra: Vec<Param>,
    /// The parameter section's processor byte, when a test wants a wrong one.
    pub processor_byte: Option<u8>,
}

impl Writer {
    pub fn new(processor: Processor, scale: f32) -> Writer {
        Writer {
            processor,
            scale,
            rate: 100.0,
            labels: Vec::new(),
            frames: Vec::new(),
            analog_channels: 0,
            analog_per_frame: 0,
            analog: Vec::new(),
            header_range: None,
            point_frames: None,
            extra: Vec::new(),
            processor_byte: None,
        }
    }

    /// `points` markers called `M1`, `M2`, ... over `frames` frames: point p at frame f is at
    /// (100 p + f, −(100 p + f), 10 f + 0.5) with residual word 0x0203 (camera mask 2, residual 3 × |scale|).
    pub fn ramp(processor: Processor, scale: f32, points: usize, frames: usize) -> Writer {
        let mut w = Writer::new(processor, scale);
        w.labels = (1..=points).map(|p| format!("M{p}")).collect();
        w.frames = (0..frames)
            .map(|f| {
                (0..points)
                    .map(|p| {
                        let a = (100 * p + f) as f32;
                        [a, -a, 10.0 * f as f32 + 0.5, 515.0]
                    })
                    .collect()
            })
            .collect();
        w
    }

    fn i16(&self, v: i16) -> [u8; 2] {
        match self.processor {
            Processor::Mips => v.to_be_bytes(),
            _ => v.to_le_bytes(),
        }
    }

    fn f32(&self, v: f32) -> [u8; 4] {
        match self.processor {
            Processor::Intel => v.to_le_bytes(),
            Processor::Mips => v.to_be_bytes(),
            Processor::Dec => vax_bytes(v),
        }
    }

    fn params(&self, data_block: u16) -> Vec<Param> {
        let mut list = vec![
            param(
                "POINT",
                "USED",
                PValue::Ints(vec![self.labels.len() as i16]),
            ),
            param("POINT", "SCALE", PValue::Floats(vec![self.scale])),
            param("POINT", "RATE", PValue::Floats(vec![self.rate])),
            param("POINT", "DATA_START", PValue::Ints(vec![data_block as i16])),
            param("POINT", "LABELS", PValue::Strings(self.labels.clone())),
            param("POINT", "UNITS", PValue::Text("mm".into())),
        ];
        match &self.point_frames {
            None => list.push(param(
                "POINT",
                "FRAMES",
                PValue::Ints(vec![self.frames.len() as u16 as i16]),
            )),
            Some(Some(v)) => list.push(param("POINT", "FRAMES", v.clone())),
            Some(None) => {}
        }
        if self.analog_channels > 0 {
            list.push(param(
                "ANALOG",
                "USED",
                PValue::Ints(vec![self.analog_channels as i16]),
            ));
            list.push(param(
                "ANALOG",
                "RATE",
                PValue::Floats(vec![self.rate * self.analog_per_frame as f32]),
            ));
        }
        for e in &self.extra {
            match list
                .iter_mut()
                .find(|p| p.group == e.group && p.name == e.name)
            {
                Some(p) => *p = e.clone(),
                None => list.push(e.clone()),
            }
        }
        list
    }

    fn section(&self, data_block: u16) -> Vec<u8> {
        let params = self.params(data_block);
        let mut groups: Vec<String> = Vec::new();
        for p in &params {
            if !groups.contains(&p.group) {
                groups.push(p.group.clone());
            }
        }
        let mut records: Vec<Vec<u8>> = Vec::new();
        for (i, g) in groups.iter().enumerate() {
            let mut r = vec![g.len() as u8, (-(i as i8 + 1)) as u8];
            r.extend(g.as_bytes());
            r.extend([0, 0]); // offset, patched below
            r.push(0); // no description
            records.push(r);
        }
        for p in &params {
            let id = groups.iter().position(|g| *g == p.group).unwrap_or(0) as u8 + 1;
            let mut r = vec![p.name.len() as u8, id];
            r.extend(p.name.as_bytes());
            r.extend([0, 0]);
            let (kind, dims, data): (i8, Vec<u8>, Vec<u8>) = match &p.value {
                PValue::Ints(v) => (
                    2,
                    if v.len() == 1 {
                        vec![]
                    } else {
                        vec![v.len() as u8]
                    },
                    v.iter().flat_map(|&x| self.i16(x)).collect(),
                ),
                PValue::Floats(v) => (
                    4,
                    if v.len() == 1 {
                        vec![]
                    } else {
                        vec![v.len() as u8]
                    },
                    v.iter().flat_map(|&x| self.f32(x)).collect(),
                ),
                PValue::Text(t) => (-1, vec![t.len() as u8], t.as_bytes().to_vec()),
                PValue::Strings(v) => {
                    let width = v.iter().map(String::len).max().unwrap_or(0);
                    let mut data = Vec::new();
                    for s in v {
                        data.extend(format!("{s:width$}").as_bytes());
                    }
                    (-1, vec![width as u8, v.len() as u8], data)
                }
                PValue::Raw { kind, dims, data } => (*kind, dims.clone(), data.clone()),
            };
            r.push(kind as u8);
            r.push(dims.len() as u8);
            r.extend(&dims);
            r.extend(&data);
            r.push(0);
            records.push(r);
        }
        let mut out = vec![
            1,
            0x50,
            0,
            self.processor_byte.unwrap_or(self.processor.byte()),
        ];
        let n = records.len();
        for (i, mut r) in records.into_iter().enumerate() {
            let name_len = usize::from(r[0]);
            let offset_at = 2 + name_len;
            // The offset counts from the offset word itself; 0 marks the last record.
            let step = if i + 1 == n {
                0
            } else {
                (r.len() - offset_at) as i16
            };
            r[offset_at..offset_at + 2].copy_from_slice(&self.i16(step));
            out.extend(r);
        }
        let blocks = out.len().div_ceil(512);
        out.resize(blocks * 512, 0);
        out[2] = blocks as u8;
        out
    }

    pub fn bytes(&self) -> Vec<u8> {
        // The section's size does not depend on the DATA_START value, so a first pass finds it.
        let blocks = self.section(0).len() / 512;
        let data_block = (2 + blocks) as u16;
        let section = self.section(data_block);

        let points = self.labels.len();
        let frames = self.frames.len();
        let (first, last) = self.header_range.unwrap_or((1, frames as u16));
        let mut header = vec![0u8; 512];
        header[0] = 2;
        header[1] = 0x50;
        let put16 = |word: usize, v: i16, h: &mut Vec<u8>| {
            h[2 * (word - 1)..2 * word].copy_from_slice(&self.i16(v));
        };
        put16(2, points as i16, &mut header);
        put16(
            3,
            (self.analog_channels * self.analog_per_frame) as i16,
            &mut header,
        );
        put16(4, first as i16, &mut header);
        put16(5, last as i16, &mut header);
        put16(9, data_block as i16, &mut header);
        put16(10, self.analog_per_frame as i16, &mut header);
        header[12..16].copy_from_slice(&self.f32(self.scale));
        header[20..24].copy_from_slice(&self.f32(self.rate));

        let mut out = header;
        out.extend(section);
        for (f, frame) in self.frames.iter().enumerate() {
            for s in frame {
                if self.scale > 0.0 {
                    for c in &s[..3] {
                        out.extend(self.i16((c / self.scale).round() as i16));
                    }
                    out.extend(self.i16(s[3] as i16));
                } else {
                    for c in s {
                        out.extend(self.f32(*c));
                    }
                }
            }
            if let Some(samples) = self.analog.get(f) {
                for &v in samples {
                    if self.scale > 0.0 {
                        out.extend(self.i16(v as i16));
                    } else {
                        out.extend(self.f32(v));
                    }
                }
            }
        }
        out.resize(out.len().div_ceil(512) * 512, 0);
        out
    }
}

/// VAX F-floating by arithmetic: |v| = m × 2^(E − 128) with m in [0.5, 1); the 23 bits after m's leading 1 are
/// the fraction. Stored as two little-endian words, sign-exponent word first.
pub fn vax_bytes(v: f32) -> [u8; 4] {
    if v == 0.0 {
        return [0; 4];
    }
    let mut m = f64::from(v.abs());
    let mut e: i32 = 128;
    while m >= 1.0 {
        m /= 2.0;
        e += 1;
    }
    while m < 0.5 {
        m *= 2.0;
        e -= 1;
    }
    assert!((1..=255).contains(&e), "{v} is outside VAX F range");
    let fraction = ((m - 0.5) * f64::from(1u32 << 24)).round() as u32;
    let sign = u32::from(v < 0.0);
    let bits = (sign << 31) | ((e as u32) << 23) | fraction;
    let high = ((bits >> 16) as u16).to_le_bytes();
    let low = (bits as u16).to_le_bytes();
    [high[0], high[1], low[0], low[1]]
}
