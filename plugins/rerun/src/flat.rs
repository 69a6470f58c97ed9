//! Components stored flat: those whose Arrow form is a primitive array (colours, radii,
//! scalars) or a fixed-size list of primitives (points, translations, 3×3 matrices). A column
//! of them keeps every number of every row in one vector, which becomes the Arrow buffer without
//! a copy when the column is sent ([`flat_array`]).
//!
//! The Rerun types' own serialisation (`Loggable::to_arrow`) builds the same arrays through
//! several temporary vectors per batch; in the recording benchmark that was most of the time
//! spent sending the buffered rows. The arrays are the same: the Arrow data type is the
//! component's own (`Loggable::arrow_datatype`), and `tests::flat_arrays_equal_the_sdk_s`
//! compares every stored type with `to_arrow` of the same values.

use std::sync::Arc;

use re_sdk::Loggable;
use re_sdk::external::arrow::array::{Array, ArrayRef, FixedSizeListArray, PrimitiveArray};
use re_sdk::external::arrow::buffer::ScalarBuffer;
use re_sdk::external::arrow::datatypes::{
    ArrowPrimitiveType, DataType, Float32Type, Float64Type, UInt32Type,
};
use re_sdk::external::arrow::error::ArrowError;
use re_sdk_types::components::{Color, Position3D, Radius, Scalar, TransformMat3x3, Translation3D};
use re_sdk_types::datatypes::Vec3D;

/// The numbers of a flat component's Arrow array.
pub type Native<C> = <<C as Flat>::Prim as ArrowPrimitiveType>::Native;

/// A component whose Arrow form is `WIDTH` numbers of type `Prim` per value, with no nulls.
pub trait Flat: Loggable + Clone + Send + Sync + 'static {
    /// The Arrow primitive type of the numbers.
    type Prim: ArrowPrimitiveType;
    /// Numbers per value: 1 for a primitive array, n > 1 for a fixed-size list of n.
    const WIDTH: usize;
    /// Appends the value's numbers to `out`, in the order of its Arrow form.
    fn append(&self, out: &mut Vec<Native<Self>>);
}

impl Flat for Vec3D {
    type Prim = Float32Type;
    const WIDTH: usize = 3;
    fn append(&self, out: &mut Vec<f32>) {
        out.extend_from_slice(&self.0);
    }
}

impl Flat for Position3D {
    type Prim = Float32Type;
    const WIDTH: usize = 3;
    fn append(&self, out: &mut Vec<f32>) {
        out.extend_from_slice(&self.0.0);
    }
}

impl Flat for Translation3D {
    type Prim = Float32Type;
    const WIDTH: usize = 3;
    fn append(&self, out: &mut Vec<f32>) {
        out.extend_from_slice(&self.0.0);
    }
}

impl Flat for TransformMat3x3 {
    type Prim = Float32Type;
    const WIDTH: usize = 9;
    fn append(&self, out: &mut Vec<f32>) {
        out.extend_from_slice(&self.0.0);
    }
}

impl Flat for Color {
    type Prim = UInt32Type;
    const WIDTH: usize = 1;
    fn append(&self, out: &mut Vec<u32>) {
        out.push(self.0.0);
    }
}

impl Flat for Radius {
    type Prim = Float32Type;
    const WIDTH: usize = 1;
    fn append(&self, out: &mut Vec<f32>) {
        out.push(self.0.0);
    }
}

impl Flat for Scalar {
    type Prim = Float64Type;
    const WIDTH: usize = 1;
    fn append(&self, out: &mut Vec<f64>) {
        out.push(self.0.0);
    }
}

/// The Arrow array of the values whose numbers are `numbers` (`C::WIDTH` per value, as
/// [`Flat::append`] wrote them): the array `C::to_arrow` makes of the same values. The vector
/// becomes the array's buffer. Errors: `numbers` is not a whole number of values, or `C`'s Arrow
/// type is not `WIDTH` numbers of `Prim` (a wrong `Flat` implementation).
pub fn flat_array<C: Flat>(numbers: Vec<Native<C>>) -> Result<ArrayRef, ArrowError> {
    let wrong = |datatype: &DataType| {
        ArrowError::SchemaError(format!(
            "{} cannot be stored flat: its Arrow type is {datatype}",
            std::any::type_name::<C>()
        ))
    };
    let values = PrimitiveArray::<C::Prim>::new(ScalarBuffer::from(numbers), None);
    match C::arrow_datatype() {
        DataType::FixedSizeList(field, n)
            if usize::try_from(n).ok() == Some(C::WIDTH)
                && field.data_type() == values.data_type()
                && !field.is_nullable() =>
        {
            Ok(Arc::new(FixedSizeListArray::try_new(
                field,
                n,
                Arc::new(values),
                None,
            )?))
        }
        datatype if C::WIDTH == 1 && &datatype == values.data_type() => Ok(Arc::new(values)),
        datatype => Err(wrong(&datatype)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::borrow::Cow;

    /// `flat_array` of `values` and the SDK's `to_arrow` of them are the same array.
    fn same<C: Flat>(values: &[C]) {
        let mut numbers = Vec::new();
        for v in values {
            v.append(&mut numbers);
        }
        assert_eq!(numbers.len(), values.len() * C::WIDTH);
        let ours = flat_array::<C>(numbers).unwrap();
        let sdk = C::to_arrow(values.iter().map(Cow::Borrowed)).unwrap();
        assert_eq!(
            ours.data_type(),
            sdk.data_type(),
            "{}",
            std::any::type_name::<C>()
        );
        assert_eq!(
            ours.to_data(),
            sdk.to_data(),
            "{}",
            std::any::type_name::<C>()
        );
    }

    #[test]
    fn flat_arrays_equal_the_sdk_s() {
        let v = |k: f32| [k, -2.5 * k, k * k + 0.125];
        let points: Vec<[f32; 3]> = (0..7).map(|k| v(k as f32)).collect();
        same(&points.iter().map(|p| Vec3D(*p)).collect::<Vec<_>>());
        same(
            &points
                .iter()
                .map(|p| Position3D::from(*p))
                .collect::<Vec<_>>(),
        );
        same(
            &points
                .iter()
                .map(|p| Translation3D::from(*p))
                .collect::<Vec<_>>(),
        );
        same(
            &(0..4)
                .map(|k| {
                    let k = k as f32;
                    TransformMat3x3::from([v(k), v(k + 1.0), v(-k)])
                })
                .collect::<Vec<_>>(),
        );
        same(&[
            Color::from([191u8, 0, 64, 255]),
            Color::from([0u8, 1, 2, 3]),
        ]);
        same(&[Radius::new_ui_points(2.5), Radius::new_scene_units(0.01)]);
        same(&[Scalar::from(0.75), Scalar::from(-1e300), Scalar::from(0.0)]);
        // Empty batches too.
        same::<Position3D>(&[]);
        same::<Scalar>(&[]);
    }

    #[test]
    fn a_partial_value_is_an_error_not_a_panic() {
        assert!(flat_array::<Position3D>(vec![1.0, 2.0]).is_err());
    }
}
