use super::*;

/// One light with the lecture's red material: ambient 0.1, diffuse
/// 0.5·N·L·attenuation, white specular.
fn parts(lambertian: f64, attenuation: f64, specular: f64) -> PixelParts {
    let ambient = DVec3::new(0.1, 0.0, 0.0);
    let kd = DVec3::new(0.5, 0.0, 0.0);
    PixelParts {
        triangle: (0, 0),
        emission: DVec3::ZERO,
        kd_texel: kd,
        lights: vec![LightTerms {
            j: 0,
            lambertian,
            spec_angle: 0.0,
            spot: 1.0,
            attenuation,
            specular,
            ambient,
            specular_term: DVec3::ONE * specular * attenuation,
            diffuse: DVec3::ONE * lambertian * attenuation,
        }],
        diffuse_colours: vec![kd],
        specular_colours: vec![DVec3::ONE],
        phong: false,
        transfer: Transfer::Gamma(2.2),
    }
}

/// The pixel a port writes with the reference's parts but `linear`.
fn pixel(parts: PixelParts, linear: DVec3) -> FailingPixel {
    let code = |c: f64| (encode(c, parts.transfer) * 255.0).round() as u8;
    let reference = parts.linear();
    let set = |c: f64| (code(c).saturating_sub(1), code(c));
    FailingPixel {
        at: (0, 0),
        code: [code(linear.x), code(linear.y), code(linear.z), 255],
        nearest: [set(reference.x), set(reference.y), set(reference.z)],
        miss: 10,
        parts: Some(parts),
    }
}

const AMBIENT: usize = 1;
const DIFFUSE: usize = 2;
const SPECULAR: usize = 3;

#[test]
fn a_code_inverts_the_transfer_on_its_whole_interval() {
    // Code 128 of gamma 2.2 comes from an encoded 127/255..=129/255.
    let (lo, hi) = linear_interval(128, 0.0, Transfer::Gamma(2.2));
    assert!((lo - (127.0_f64 / 255.0).powf(2.2)).abs() < 1e-15);
    assert!((hi - (129.0_f64 / 255.0).powf(2.2)).abs() < 1e-15);
    // The clamps leave the ends open.
    assert_eq!(linear_interval(0, 0.0, Transfer::Srgb).0, f64::NEG_INFINITY);
    assert_eq!(linear_interval(255, 0.0, Transfer::Srgb).1, f64::INFINITY);
    // An _SRGB target's encoder may be one code off.
    let (a, _) = linear_interval(100, 0.0, Transfer::Srgb);
    let (b, _) = linear_interval(100, 0.0, Transfer::SrgbTarget);
    assert!(b < a);
}

#[test]
fn where_only_ambient_contributes_the_codes_fit_the_ambient_part() {
    // Past the terminator: ambient alone, and the port wrote 0.2.
    let p = pixel(parts(0.0, 2.0, 0.0), DVec3::new(0.2, 0.0, 0.0));
    let (lo, hi) = fit(&p, AMBIENT).expect("the ambient part fits");
    assert!(lo < 2.0 && 2.0 < hi, "{lo}..{hi}");
    // Diffuse may take the difference too (its colour is red) ...
    assert!(fit(&p, DIFFUSE).is_some());
    // ... but not specular: it is white, and G and B stayed 0.
    assert_eq!(fit(&p, SPECULAR), None);
}

#[test]
fn a_part_the_reference_has_at_zero_still_fits_by_its_colour() {
    // The port added white specular where the reference has none.
    let p = pixel(parts(0.0, 1.0, 0.0), DVec3::new(0.15, 0.05, 0.05));
    let (lo, hi) = fit(&p, SPECULAR).expect("the specular part fits");
    assert!(lo < 0.05 && 0.05 < hi, "{lo}..{hi}");
    assert_eq!(fit(&p, AMBIENT), None, "ambient is red alone");
}

#[test]
fn a_factor_that_tracks_the_attenuation_names_the_part_and_the_term() {
    // The ambient part times the attenuation, at pixels lit and unlit
    // with several attenuations.
    let pixels: Vec<FailingPixel> = [(0.0, 1.5), (0.0, 2.5), (0.3, 2.0), (0.6, 3.0)]
        .into_iter()
        .map(|(l, a)| {
            let reference = parts(l, a, 0.0);
            let port = reference.linear() + DVec3::new(0.1 * (a - 1.0), 0.0, 0.0);
            pixel(reference, port)
        })
        .collect();
    let line = explain_case(&pixels).expect("a line");
    assert!(
        line.starts_with("the differences fit the ambient part"),
        "{line}"
    );
    assert!(line.contains("times light 0's attenuation"), "{line}");
    assert!(line.contains("at 4 of 4 pixels"), "{line}");
}

#[test]
fn the_message_names_only_the_failing_channel() {
    let p = pixel(parts(0.3, 1.0, 0.0), DVec3::new(0.5, 0.0, 0.0));
    let text = p.describe("full");
    assert!(text.starts_with("full pixel: R code "), "{text}");
    assert!(
        !text.contains("G code") && !text.contains("A code"),
        "{text}"
    );
    assert!(
        text.contains("G 0 in ") && text.contains("R: ambient 0.1000"),
        "{text}"
    );
}
