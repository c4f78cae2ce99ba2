//! The boundary: no panic, null pointer or bad value crosses it. Errors become status codes,
//! and their one-line message is kept per thread for `eepa_last_error`.

use std::cell::{Cell, RefCell};
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::ffi::*;

/// What can go wrong in a call, with the message the caller will read.
#[derive(Debug)]
pub enum Error {
    NullPointer(&'static str),
    /// A parameter broke a rule: its eepa_param code and the message.
    InvalidParam(eepa_param, String),
    InvalidInput(String),
    NotPrepared,
    OutOfRange(String),
}

impl Error {
    fn status(&self) -> eepa_status {
        match self {
            Error::NullPointer(_) => eepa_status_EEPA_ERR_NULL_POINTER,
            Error::InvalidParam(..) => eepa_status_EEPA_ERR_INVALID_PARAM,
            Error::InvalidInput(_) => eepa_status_EEPA_ERR_INVALID_INPUT,
            Error::NotPrepared => eepa_status_EEPA_ERR_NOT_PREPARED,
            Error::OutOfRange(_) => eepa_status_EEPA_ERR_OUT_OF_RANGE,
        }
    }

    fn message(&self) -> String {
        match self {
            Error::NullPointer(name) => format!("argument `{name}` is a null pointer"),
            Error::InvalidParam(_, m) | Error::InvalidInput(m) | Error::OutOfRange(m) => m.clone(),
            Error::NotPrepared => "the eepa_prepared struct was not filled by eepa_prepare".to_string(),
        }
    }

    fn param(&self) -> eepa_param {
        match self {
            Error::InvalidParam(param, _) => *param,
            _ => eepa_param_EEPA_PARAM_NONE,
        }
    }
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
    static LAST_PARAM: Cell<eepa_param> = const { Cell::new(eepa_param_EEPA_PARAM_NONE) };
}

/// This thread's last failed call's eepa_param (EEPA_PARAM_NONE if none, or not a parameter).
pub fn last_error_param() -> eepa_param {
    LAST_PARAM.with(Cell::get)
}

fn set_last_error(message: String, param: eepa_param) {
    LAST_PARAM.with(|cell| cell.set(param));
    // A message with an interior NUL would be cut; replace NULs so it never fails.
    let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|cell| *cell.borrow_mut() = message);
}

/// Pointer to this thread's last message; valid until the next failing call on this thread.
pub fn last_error_ptr() -> *const c_char {
    LAST_ERROR.with(|cell| cell.borrow().as_ptr())
}

/// Run `body` at the boundary: Ok → EEPA_OK; Err → its status, message kept; panic →
/// EEPA_ERR_INTERNAL with the panic's message.
pub fn call(body: impl FnOnce() -> Result<(), Error>) -> i32 {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => eepa_status_EEPA_OK as i32,
        Ok(Err(error)) => {
            set_last_error(error.message(), error.param());
            error.status() as i32
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_string());
            set_last_error(format!("internal error in eepa (please report): {what}"), eepa_param_EEPA_PARAM_NONE);
            eepa_status_EEPA_ERR_INTERNAL as i32
        }
    }
}

/// A read-only input struct.
pub unsafe fn in_ptr<'a, T>(ptr: *const T, name: &'static str) -> Result<&'a T, Error> {
    // SAFETY: the caller promises a non-null pointer points at a valid T (header contract);
    // null is checked here.
    unsafe { ptr.as_ref() }.ok_or(Error::NullPointer(name))
}

/// An output (or in/out) struct.
pub unsafe fn out_ptr<'a, T>(ptr: *mut T, name: &'static str) -> Result<&'a mut T, Error> {
    // SAFETY: as in_ptr, for a writable T.
    unsafe { ptr.as_mut() }.ok_or(Error::NullPointer(name))
}

/// `len` doubles of history.
pub unsafe fn slice_ptr<'a>(ptr: *mut f64, len: usize, name: &'static str) -> Result<&'a mut [f64], Error> {
    if ptr.is_null() {
        return Err(Error::NullPointer(name));
    }
    // SAFETY: the header requires `len` (= eepa_history_size) writable doubles at `ptr`.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, len) })
}

/// Static description of a status code.
pub fn status_message(status: i32) -> &'static CStr {
    let text: &'static [u8] = match status as eepa_status {
        eepa_status_EEPA_OK => b"ok\0",
        eepa_status_EEPA_ERR_NULL_POINTER => b"a required pointer argument was NULL\0",
        eepa_status_EEPA_ERR_INVALID_PARAM => b"a parameter broke a rule\0",
        eepa_status_EEPA_ERR_INVALID_INPUT => b"an input was non-finite or out of range\0",
        eepa_status_EEPA_ERR_NOT_PREPARED => b"parameters not prepared by eepa_prepare\0",
        eepa_status_EEPA_ERR_OUT_OF_RANGE => b"index out of range\0",
        eepa_status_EEPA_ERR_INTERNAL => b"internal error in eepa (a caught panic)\0",
        _ => b"unknown status code\0",
    };
    CStr::from_bytes_with_nul(text).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_an_internal_error_with_its_message() {
        let status = call(|| panic!("boom in the kernel"));
        assert_eq!(status, eepa_status_EEPA_ERR_INTERNAL as i32);
        let message = unsafe { CStr::from_ptr(last_error_ptr()) }.to_str().unwrap().to_string();
        assert!(message.contains("boom in the kernel"), "{message}");
        assert_eq!(last_error_param(), eepa_param_EEPA_PARAM_NONE);
    }

    #[test]
    fn a_parameter_error_keeps_its_code_until_the_next_failure() {
        let status = call(|| Err(Error::InvalidParam(eepa_param_EEPA_PARAM_RESTITUTION, "e".into())));
        assert_eq!(status, eepa_status_EEPA_ERR_INVALID_PARAM as i32);
        assert_eq!(last_error_param(), eepa_param_EEPA_PARAM_RESTITUTION);
        assert_eq!(call(|| Ok(())), 0);
        assert_eq!(last_error_param(), eepa_param_EEPA_PARAM_RESTITUTION);
        call(|| Err(Error::NotPrepared));
        assert_eq!(last_error_param(), eepa_param_EEPA_PARAM_NONE);
    }

    #[test]
    fn every_status_has_a_message() {
        for s in -1..10 {
            assert!(!status_message(s).to_bytes().is_empty());
        }
    }
}
