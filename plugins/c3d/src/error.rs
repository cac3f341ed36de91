//! What can make a C3D file unreadable. Everything milder is a warning on the [`crate::C3d`].

/// A file the reader could not use, with the file's name in front of every message.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}: {kind}")]
pub struct C3dError {
    pub file: String,
    pub kind: ErrorKind,
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ErrorKind {
    #[error("cannot read the file: {0}")]
    Io(String),
    #[error("the file is empty")]
    Empty,
    #[error("truncated header: the file has {len} bytes, the C3D header block alone has 512")]
    TruncatedHeader { len: usize },
    #[error("not a C3D file: byte 2 of the header is 0x{found:02X}, a C3D file has 0x50 there")]
    NotC3d { found: u8 },
    #[error(
        "header byte 1 points the parameter section at block 0; blocks are numbered from 1 and the header is block 1"
    )]
    ParameterBlockZero,
    #[error(
        "header byte 1 points the parameter section at block {block} (byte {offset}), beyond the end of the file ({len} bytes)"
    )]
    ParameterPointer {
        block: u8,
        offset: usize,
        len: usize,
    },
    /// The data section holds nothing the reader can use.
    #[error("data section at block {block} (byte {offset}): {message}")]
    Data {
        block: usize,
        offset: usize,
        message: String,
    },
}

impl ErrorKind {
    pub(crate) fn at(self, file: &str) -> C3dError {
        C3dError {
            file: file.to_string(),
            kind: self,
        }
    }
}
