//! Pretty-printed JSON that refuses NaN and ±∞.
//!
//! serde_json silently writes non-finite floats as `null`; a result summary with a `null`
//! peak temperature is worse than no summary. So the value is first walked by
//! [`FiniteCheck`], a serializer that produces nothing and fails at the first non-finite
//! float, reporting its location as a path like `cases[2].max_temperature`.

use std::fmt::{self, Display};
use std::path::Path;

use serde::ser::{self, Serialize};

use crate::{atomic_write, OutputError};

/// Serialize `value` as pretty JSON (serde_json) and write it atomically to `path`.
///
/// A NaN or infinite float anywhere in `value` gives [`OutputError::NonFinite`] whose
/// `what` is the location, e.g. `JSON value at "steps[3].t_max"`.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    let mut location = String::new();
    if let Err(e) = value.serialize(FiniteCheck {
        path: &mut location,
    }) {
        return Err(match e {
            CheckError::NonFinite { at, value } => OutputError::NonFinite {
                path: path.to_path_buf(),
                what: format!("JSON value at {at:?}"),
                index: 0,
                value,
            },
            CheckError::Custom(reason) => OutputError::invalid(path, reason),
        });
    }
    let mut bytes = serde_json::to_vec_pretty(value).map_err(|source| OutputError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    bytes.push(b'\n');
    atomic_write(path, &bytes)
}

/// Failure of [`FiniteCheck`].
#[derive(Debug)]
enum CheckError {
    NonFinite { at: String, value: f64 },
    Custom(String),
}

impl Display for CheckError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckError::NonFinite { at, value } => write!(f, "non-finite {value} at {at}"),
            CheckError::Custom(msg) => f.write_str(msg),
        }
    }
}

impl std::error::Error for CheckError {}

impl ser::Error for CheckError {
    fn custom<T: Display>(msg: T) -> Self {
        CheckError::Custom(msg.to_string())
    }
}

/// A serializer that only checks floats; `path` is the location of the current value.
struct FiniteCheck<'a> {
    path: &'a mut String,
}

impl<'a> FiniteCheck<'a> {
    fn compound(self) -> Compound<'a> {
        Compound {
            check: self,
            index: 0,
            key: String::new(),
        }
    }

    fn float(self, v: f64) -> Result<(), CheckError> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(CheckError::NonFinite {
                at: if self.path.is_empty() {
                    "<root>".to_string()
                } else {
                    self.path.clone()
                },
                value: v,
            })
        }
    }

    /// Check `value` with `segment` appended to the path.
    fn child<T: Serialize + ?Sized>(&mut self, segment: &str, value: &T) -> Result<(), CheckError> {
        let len = self.path.len();
        self.path.push_str(segment);
        let result = value.serialize(FiniteCheck {
            path: &mut *self.path,
        });
        self.path.truncate(len);
        result
    }

    fn field<T: Serialize + ?Sized>(&mut self, key: &str, value: &T) -> Result<(), CheckError> {
        let segment = if self.path.is_empty() {
            key.to_string()
        } else {
            format!(".{key}")
        };
        self.child(&segment, value)
    }
}

/// Compound state: the path plus a running index for sequences.
struct Compound<'a> {
    check: FiniteCheck<'a>,
    index: usize,
    /// The last map key, rendered for the path.
    key: String,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CheckError> {
        let segment = format!("[{}]", self.index);
        self.index += 1;
        self.check.child(&segment, value)
    }
}

macro_rules! ok_scalars {
    ($($method:ident: $ty:ty),*) => {
        $(fn $method(self, _v: $ty) -> Result<(), CheckError> { Ok(()) })*
    };
}

impl<'a> ser::Serializer for FiniteCheck<'a> {
    type Ok = ();
    type Error = CheckError;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ok_scalars!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16,
        serialize_i32: i32, serialize_i64: i64, serialize_i128: i128, serialize_u8: u8,
        serialize_u16: u16, serialize_u32: u32, serialize_u64: u64, serialize_u128: u128,
        serialize_char: char, serialize_str: &str, serialize_bytes: &[u8],
        serialize_unit_struct: &'static str);

    fn serialize_f32(self, v: f32) -> Result<(), CheckError> {
        self.float(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), CheckError> {
        self.float(v)
    }
    fn serialize_none(self) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), CheckError> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), CheckError> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        mut self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), CheckError> {
        self.field(variant, value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound())
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound())
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound())
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound())
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound())
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound())
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Compound<'a>, CheckError> {
        Ok(self.compound())
    }
}

macro_rules! seq_like {
    ($($trait:ident :: $method:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = CheckError;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CheckError> {
                self.element(value)
            }
            fn end(self) -> Result<(), CheckError> {
                Ok(())
            }
        }
    )*};
}

seq_like!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

macro_rules! struct_like {
    ($($trait:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = CheckError;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                value: &T,
            ) -> Result<(), CheckError> {
                self.check.field(key, value)
            }
            fn end(self) -> Result<(), CheckError> {
                Ok(())
            }
        }
    )*};
}

struct_like!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = CheckError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), CheckError> {
        self.check.child("{key}", key)?;
        self.key = match serde_json::to_value(key) {
            Ok(serde_json::Value::String(s)) => s,
            Ok(other) => other.to_string(),
            Err(e) => return Err(CheckError::Custom(e.to_string())),
        };
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), CheckError> {
        let key = std::mem::take(&mut self.key);
        self.check.field(&key, value)
    }
    fn end(self) -> Result<(), CheckError> {
        Ok(())
    }
}
