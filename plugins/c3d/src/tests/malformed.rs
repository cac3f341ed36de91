//! Broken and unusual inputs: each gives the right error or warning, and none panics.

use super::writer::{PValue, Writer, param};
use super::{PYOMECA, TENNIS, WALK};
use crate::{C3d, ErrorKind, Processor, read_bytes};

fn error(bytes: &[u8]) -> ErrorKind {
    match read_bytes(bytes, "bad.c3d") {
        Ok(c) => panic!("expected an error, read {} frames", c.frames),
        Err(e) => {
            assert_eq!(e.file, "bad.c3d");
            assert!(e.to_string().starts_with("bad.c3d: "), "{e}");
            e.kind
        }
    }
}

fn ok(bytes: &[u8]) -> C3d {
    read_bytes(bytes, "odd.c3d").unwrap_or_else(|e| panic!("{e}"))
}

fn warned(c: &C3d, words: &[&str]) -> bool {
    c.warnings
        .iter()
        .any(|w| words.iter().all(|word| w.contains(word)))
}

#[test]
fn inputs_that_are_not_readable_c3d() {
    let good = Writer::ramp(Processor::Intel, -1.0, 2, 5).bytes();
    let with = |edit: &dyn Fn(&mut Vec<u8>)| {
        let mut b = good.clone();
        edit(&mut b);
        b
    };
    let cases: Vec<(&str, Vec<u8>, ErrorKind)> = vec![
        ("empty", vec![], ErrorKind::Empty),
        ("one byte", vec![2], ErrorKind::TruncatedHeader { len: 1 }),
        (
            "truncated header",
            good[..300].to_vec(),
            ErrorKind::TruncatedHeader { len: 300 },
        ),
        (
            "byte 2 is not 0x50",
            with(&|b| b[1] = 0x89),
            ErrorKind::NotC3d { found: 0x89 },
        ),
        (
            "text file",
            b"Trajectories\n100\n".to_vec(),
            ErrorKind::NotC3d { found: b'r' },
        ),
        (
            "parameter pointer 0",
            with(&|b| b[0] = 0),
            ErrorKind::ParameterBlockZero,
        ),
        (
            "parameter pointer past the end",
            with(&|b| b[0] = 200),
            ErrorKind::ParameterPointer {
                block: 200,
                offset: 199 * 512,
                len: good.len(),
            },
        ),
    ];
    for (what, bytes, expected) in cases {
        assert_eq!(error(&bytes), expected, "{what}");
    }
}

#[test]
fn messages_name_the_file_and_what_failed() {
    let good = Writer::ramp(Processor::Intel, -1.0, 2, 5).bytes();
    let mut b = good.clone();
    b[0] = 200;
    let message = read_bytes(&b, "walk.c3d").expect_err("bad").to_string();
    assert_eq!(
        message,
        format!(
            "walk.c3d: header byte 1 points the parameter section at block 200 (byte 101888), beyond the end \
             of the file ({} bytes)",
            good.len()
        )
    );
    let message = read_bytes(&[], "walk.c3d").expect_err("empty").to_string();
    assert_eq!(message, "walk.c3d: the file is empty");
}

#[test]
fn truncated_data_gives_the_whole_frames_with_a_warning() {
    // 2 float points: 32 bytes a frame; the file is cut 3.5 frames into the data.
    let w = Writer::ramp(Processor::Intel, -1.0, 2, 10);
    let bytes = w.bytes();
    let data_at = 2 * 512;
    let c = ok(&bytes[..data_at + 3 * 32 + 16]);
    assert_eq!(c.frames, 3);
    assert!(
        warned(&c, &["POINT:FRAMES says 10 frames", "only 3 whole frames"]),
        "{:?}",
        c.warnings
    );
    assert_eq!(c.points[1].x[2], 102.0);
}

#[test]
fn data_that_holds_no_frame_is_an_error() {
    let w = Writer::ramp(Processor::Intel, -1.0, 2, 10);
    let bytes = w.bytes();
    match error(&bytes[..2 * 512 + 20]) {
        ErrorKind::Data {
            block,
            offset,
            message,
        } => {
            assert_eq!((block, offset), (3, 1024));
            assert!(message.contains("POINT:FRAMES says 10 frames"), "{message}");
            assert!(
                message.contains("short of one frame of 32 bytes"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
    // Cut at the data section's start: it starts beyond the end.
    match error(&bytes[..2 * 512]) {
        ErrorKind::Data { message, .. } => {
            assert!(
                message.contains("starts beyond the end of the file"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_parameter_with_bad_dimensions_is_skipped_with_a_warning() {
    let mut w = Writer::ramp(Processor::Intel, -1.0, 2, 4);
    // 50 int16 values declared, 4 bytes stored: the record's next offset says where it really ends. (A last
    // record has no next offset and may use the rest of the section, so another follows it.)
    w.extra = vec![
        param(
            "FORCE_PLATFORM",
            "CHANNEL",
            PValue::Raw {
                kind: 2,
                dims: vec![50],
                data: vec![1, 0, 2, 0],
            },
        ),
        param("FORCE_PLATFORM", "USED", PValue::Ints(vec![0])),
    ];
    let c = ok(&w.bytes());
    assert!(c.parameters.get("FORCE_PLATFORM", "CHANNEL").is_none());
    assert!(
        warned(
            &c,
            &[
                "parameter block at 512: FORCE_PLATFORM:CHANNEL at byte",
                "has 50 int16 values (50, 100 bytes) but the parameter holds 5 bytes",
                "skipped"
            ]
        ),
        "{:?}",
        c.warnings
    );
    assert_eq!(c.frames, 4);
    assert_eq!(c.points.len(), 2);
}

#[test]
fn bad_labels_are_skipped_and_the_points_named_by_number() {
    let mut w = Writer::ramp(Processor::Intel, -1.0, 3, 4);
    // The example of the brief: labels of 4 bytes declared for 49 points, 12 bytes stored.
    w.extra = vec![
        param(
            "POINT",
            "LABELS",
            PValue::Raw {
                kind: -1,
                dims: vec![4, 49],
                data: b"M1  M2  M3  ".to_vec(),
            },
        ),
        param("POINT", "DESCRIPTIONS", PValue::Strings(vec![])),
    ];
    let c = ok(&w.bytes());
    assert!(
        warned(
            &c,
            &[
                "POINT:LABELS at byte",
                "has 49 labels of 4 bytes but the parameter holds 13 bytes"
            ]
        ),
        "{:?}",
        c.warnings
    );
    assert!(warned(&c, &["POINT:LABELS names 0 of the 3 points"]));
    let labels: Vec<&str> = c.points.iter().map(|p| p.label.as_str()).collect();
    assert_eq!(labels, ["POINT1", "POINT2", "POINT3"]);
}

#[test]
fn an_empty_array_of_huge_dimensions_costs_nothing() {
    let mut w = Writer::ramp(Processor::Intel, -1.0, 1, 2);
    // No bytes of data, since the first dimension is 0, yet 255^9 strings by the others.
    w.extra = vec![
        param(
            "POINT",
            "LABELS",
            PValue::Raw {
                kind: -1,
                dims: vec![0, 255, 255, 255, 255, 255, 255, 255, 255, 255],
                data: vec![],
            },
        ),
        param("POINT", "DESCRIPTIONS", PValue::Strings(vec![])),
    ];
    let c = ok(&w.bytes());
    // Too many to count is none.
    assert_eq!(c.points[0].label, "POINT1");
    assert_eq!(c.frames, 2);
}

#[test]
fn an_unknown_data_type_is_skipped() {
    let mut w = Writer::ramp(Processor::Intel, -1.0, 1, 2);
    w.extra = vec![
        param(
            "POINT",
            "ODD",
            PValue::Raw {
                kind: 3,
                dims: vec![],
                data: vec![0, 0, 0],
            },
        ),
        param("POINT", "DESCRIPTIONS", PValue::Strings(vec![])),
    ];
    let c = ok(&w.bytes());
    assert!(
        warned(&c, &["POINT:ODD", "has data type 3, expected -1 (char)"]),
        "{:?}",
        c.warnings
    );
    assert_eq!(c.frames, 2);
}

/// A 16-bit count of 65535 (header and POINT:FRAMES alike) over a trial that has more frames: the data wins.
#[test]
fn a_saturated_65535_frame_count_gives_way_to_the_data() {
    for (processor, scale) in [
        (Processor::Intel, 1.0f32),
        (Processor::Intel, -1.0),
        (Processor::Dec, -1.0),
        (Processor::Mips, 1.0),
    ] {
        let mut w = Writer::ramp(processor, scale, 1, 70_000);
        w.header_range = Some((1, 65535));
        w.point_frames = Some(Some(PValue::Ints(vec![-1])));
        let c = ok(&w.bytes());
        let what = format!("{processor} scale {scale}");
        assert_eq!(c.frames, 70_000, "{what}");
        assert!(
            warned(
                &c,
                &["POINT:FRAMES says 65535 frames", "holds 70000 whole frames"]
            ),
            "{what}: {:?}",
            c.warnings
        );
        // The last frame is the writer's frame 69999 (0-based): x = 69999, stored as int16 only to 32767.
        let x = c.points[0].x[69_999];
        if scale < 0.0 {
            assert_eq!(x, 69_999.0, "{what}");
        }
    }
}

#[test]
fn trial_fields_count_past_65535_and_outrank_the_header() {
    let mut w = Writer::ramp(Processor::Intel, -1.0, 1, 70_000);
    w.header_range = Some((1, 65535));
    w.point_frames = Some(Some(PValue::Ints(vec![-1])));
    // 70000 = 0x0001_1170: low word 0x1170 = 4464, high word 1.
    w.extra = vec![
        param("TRIAL", "ACTUAL_START_FIELD", PValue::Ints(vec![1, 0])),
        param("TRIAL", "ACTUAL_END_FIELD", PValue::Ints(vec![4464, 1])),
    ];
    let c = ok(&w.bytes());
    assert_eq!(c.frames, 70_000);
    assert!(
        !warned(&c, &["holds 70000 whole frames"]),
        "{:?}",
        c.warnings
    );
    assert!(warned(
        &c,
        &["POINT:FRAMES says 65535 frames; 70000 were read"]
    ));
    assert!(warned(
        &c,
        &["header's frame range (1..65535) says 65535 frames"]
    ));
}

#[test]
fn padding_in_the_last_block_is_not_frames() {
    // 3 frames of 16 bytes (one float point) leave 464 bytes of padding in the last block: still 3 frames.
    let w = Writer::ramp(Processor::Intel, -1.0, 1, 3);
    let c = ok(&w.bytes());
    assert_eq!(c.frames, 3);
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
}

#[test]
fn an_unknown_processor_byte_is_guessed_from_the_header() {
    for processor in [Processor::Intel, Processor::Dec, Processor::Mips] {
        let mut w = Writer::ramp(processor, -1.0, 2, 3);
        w.processor_byte = Some(0);
        let c = ok(&w.bytes());
        assert_eq!(c.processor, processor);
        assert!(
            warned(&c, &["processor type byte is 0"]),
            "{:?}",
            c.warnings
        );
        assert_eq!(c.points[1].x[2], 102.0);
    }
}

#[test]
fn an_offset_pointing_back_ends_the_parameters() {
    let w = Writer::ramp(Processor::Intel, -1.0, 1, 2);
    let mut b = w.bytes();
    // The first record is the POINT group at byte 516: name length 5, id −1, "POINT", then its offset word.
    assert_eq!(&b[516..523], b"\x05\xffPOINT");
    // 0xFFFE as an unsigned offset runs far past the section.
    b[523] = 0xFE;
    b[524] = 0xFF;
    let c = ok(&b);
    assert!(
        warned(
            &c,
            &[
                "record at byte 516",
                "points at byte",
                "reading stopped there"
            ]
        ),
        "{:?}",
        c.warnings
    );
    // With no parameters, the header alone describes the data.
    assert_eq!(c.frames, 2);
    assert_eq!(c.points[0].label, "POINT1");
}

#[test]
fn a_data_pointer_into_the_header_is_an_error() {
    let w = Writer::ramp(Processor::Intel, -1.0, 1, 2);
    let mut b = w.bytes();
    // Header word 9 and POINT:DATA_START both to block 1.
    b[16] = 1;
    b[17] = 0;
    let start = b
        .windows(10)
        .position(|s| s == b"DATA_START")
        .expect("parameter");
    // name, offset word (2), type, rank: then the int16 value.
    b[start + 10 + 4] = 1;
    b[start + 10 + 5] = 0;
    match error(&b) {
        ErrorKind::Data { block, message, .. } => {
            assert_eq!(block, 1);
            assert!(
                message.starts_with("that block holds the header"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
}

/// Every prefix of a real file, and the real files with bytes of their parameter sections and headers
/// overwritten, read to an error or a file: never a panic.
#[test]
fn damaged_real_files_never_panic() {
    let walk =
        std::fs::read(format!("{}/tests/data/{WALK}", env!("CARGO_MANIFEST_DIR"))).expect("walk");
    for len in (0..8000).step_by(7).chain((8000..walk.len()).step_by(4099)) {
        let _ = read_bytes(&walk[..len], "prefix.c3d");
    }
    // A fixed linear congruential sequence, so a failure can be replayed.
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    let mut next = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 33) as usize
    };
    for (name, tries) in [(WALK, 150), (TENNIS, 60), (PYOMECA, 25)] {
        let original = std::fs::read(format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR")))
            .expect("file");
        let params_end = 512 * (1 + usize::from(original[512 + 2]));
        for _ in 0..tries {
            let mut b = original.clone();
            for _ in 0..1 + next() % 6 {
                let at = next() % params_end;
                b[at] = next() as u8;
            }
            let _ = read_bytes(&b, name);
        }
    }
}

#[test]
fn analog_used_that_disagrees_with_the_header_yields_to_the_data_length() {
    for used in [0i16, 3] {
        // Enough frames that the two readings differ by more than a block's padding.
        let mut w = Writer::ramp(Processor::Intel, -1.0, 1, 40);
        w.analog_channels = 2;
        w.analog_per_frame = 4;
        w.analog = (0..40).map(|f| vec![f as f32; 8]).collect();
        w.extra = vec![param("ANALOG", "USED", PValue::Ints(vec![used]))];
        let c = ok(&w.bytes());
        assert_eq!(c.analog.channels.len(), 2, "ANALOG:USED {used}");
        assert_eq!(
            c.analog.channels[1].values[4 * 5],
            5.0,
            "ANALOG:USED {used}"
        );
        assert!(
            warned(&c, &["but the header says 8", "so 2 channels are read"]),
            "{:?}",
            c.warnings
        );
        // The point before the analog samples is untouched.
        assert_eq!(c.points[0].x[5], 5.0);
    }
}
