//! The `repr(C)` types that cross the library boundary. Append-only: a new field goes at the end and the
//! descriptor's `size` tells the host which fields a plugin has.

use std::ffi::c_void;

/// Version of the layout below. The host refuses any other value before it reads anything else.
pub const ABI_VERSION: u32 = 1;

/// The one symbol every plugin exports: `extern "C" fn() -> *const PluginDescriptor`.
pub const ENTRY_SYMBOL: &str = "armbench_plugin_entry";

/// Status codes carried in [`RawReply::status`].
pub const STATUS_OK: i32 = 0;
pub const STATUS_ERROR: i32 = 1;
pub const STATUS_PANIC: i32 = 2;

/// What a plugin does, and so which request it receives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u32)]
pub enum PluginKind {
    /// Produces marker trajectories for a trial.
    Source = 1,
    /// Turns markers into the generalized coordinates θ_u, θ_f.
    Exercise = 2,
    /// Turns kinematics into joint torques.
    Model = 3,
}

impl PluginKind {
    pub fn from_raw(raw: u32) -> Option<Self> {
        match raw {
            1 => Some(Self::Source),
            2 => Some(Self::Exercise),
            3 => Some(Self::Model),
            _ => None,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Self::Source => "source",
            Self::Exercise => "exercise",
            Self::Model => "model",
        }
    }
}

impl std::fmt::Display for PluginKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Borrowed UTF-8 text: valid for as long as its owner says.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct RawStr {
    pub ptr: *const u8,
    pub len: usize,
}

impl RawStr {
    pub const EMPTY: RawStr = RawStr {
        ptr: std::ptr::null(),
        len: 0,
    };

    pub const fn from_static(s: &'static str) -> Self {
        RawStr {
            ptr: s.as_ptr(),
            len: s.len(),
        }
    }

    pub fn borrow(s: &str) -> Self {
        RawStr {
            ptr: s.as_ptr(),
            len: s.len(),
        }
    }

    /// # Safety
    /// `ptr` must point at `len` readable bytes for the lifetime `'a` (or be null with `len == 0`).
    pub unsafe fn as_bytes<'a>(self) -> &'a [u8] {
        if self.ptr.is_null() || self.len == 0 {
            &[]
        } else {
            // SAFETY: guaranteed by the caller.
            unsafe { std::slice::from_raw_parts(self.ptr, self.len) }
        }
    }
}

/// One named column of samples.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct RawColumn {
    pub name: RawStr,
    pub data: *const f64,
    pub len: usize,
}

/// A table: metadata as JSON text and a list of columns.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct RawTable {
    pub meta_json: RawStr,
    pub columns: *const RawColumn,
    pub n_columns: usize,
}

impl RawTable {
    pub const EMPTY: RawTable = RawTable {
        meta_json: RawStr::EMPTY,
        columns: std::ptr::null(),
        n_columns: 0,
    };
}

/// What a plugin hands back from `create` and `run`. Everything it points at belongs to the plugin and stays
/// valid and unchanged until the host passes the reply to `release`, which the host may do after later calls,
/// after the instance is destroyed, and from another thread: it keeps replies' columns rather than copying them.
#[repr(C)]
#[derive(Debug)]
pub struct RawReply {
    pub status: i32,
    pub message: RawStr,
    pub table: RawTable,
    pub owner: *mut c_void,
}

impl RawReply {
    pub const fn empty() -> Self {
        RawReply {
            status: STATUS_OK,
            message: RawStr::EMPTY,
            table: RawTable::EMPTY,
            owner: std::ptr::null_mut(),
        }
    }
}

pub type CreateFn =
    unsafe extern "C" fn(config_json: RawStr, instance: *mut *mut c_void, reply: *mut RawReply);
pub type RunFn = unsafe extern "C" fn(
    instance: *mut c_void,
    request_json: RawStr,
    input: RawTable,
    reply: *mut RawReply,
);
pub type DestroyFn = unsafe extern "C" fn(instance: *mut c_void);
pub type ReleaseFn = unsafe extern "C" fn(reply: *mut RawReply);

/// The plugin's self-description. `abi_version` and `size` come first so the host can check them before it
/// interprets anything else.
#[repr(C)]
#[derive(Debug)]
pub struct PluginDescriptor {
    pub abi_version: u32,
    pub size: u32,
    pub kind: u32,
    pub reserved: u32,
    pub name: RawStr,
    pub version: RawStr,
    pub create: CreateFn,
    pub run: RunFn,
    pub destroy: DestroyFn,
    pub release: ReleaseFn,
}

// SAFETY: a descriptor is immutable static data: pointers to 'static strings and to functions.
unsafe impl Sync for PluginDescriptor {}

/// The size of this version's descriptor: what `export_plugin!` writes in `size`.
pub const DESCRIPTOR_SIZE: u32 = std::mem::size_of::<PluginDescriptor>() as u32;

/// The size of ABI v1's descriptor as first released: every field through `release`, counted from the field
/// types so that it stays what it was whatever the struct becomes. The host accepts any `size` from this up:
/// a larger one is a later v1 with fields added at the end, which this host ignores.
pub const V1_DESCRIPTOR_SIZE: u32 = (4 * std::mem::size_of::<u32>()
    + 2 * std::mem::size_of::<RawStr>()
    + std::mem::size_of::<CreateFn>()
    + std::mem::size_of::<RunFn>()
    + std::mem::size_of::<DestroyFn>()
    + std::mem::size_of::<ReleaseFn>()) as u32;

// The first v1 fields must keep their offsets: a field goes after `release`, never before.
const _: () = assert!(
    std::mem::offset_of!(PluginDescriptor, release) + std::mem::size_of::<ReleaseFn>()
        == V1_DESCRIPTOR_SIZE as usize
);

// While the descriptor is exactly v1 the host may view any accepted plugin's descriptor as a whole
// `PluginDescriptor`. When a field is added this fails: the host must then read the v1 prefix, and each new
// field only from plugins whose `size` covers it (older ones do not have it).
const _: () = assert!(DESCRIPTOR_SIZE == V1_DESCRIPTOR_SIZE);
