# Bonded lattices against their closed-form moduli (parallel bonds, contact bonds, flat joints).
# Elastic bonded lattice (unbreakable bonds) against the closed-form lattice moduli
# (REFERENCE.md 3.3). The bound is 2 %; the discrete answer is exact for an affine field,
# up to the geometric nonlinearity O(eps) = 1e-4 and the residual imbalance (ratio 1e-7):
# 2e-3 is checked. With k_n = k_s the closed form has nu = 0: checked absolutely.
cairn_case(bonded_lattice verification/bonded_lattice.prm
  CHECK "youngs_modulus_relative_error < 2e-3" "abs(poisson_ratio_2d) < 2e-3"
        "abs(youngs_modulus_2d_closed_form_GPa - 2*math.sqrt(3)*4e10*8e10/(3*4e10+4e10)/1e9) < 1e-9")
cairn_case(bonded_lattice_ks verification/bonded_lattice.prm
  SET "Contact/shear stiffness=5e9" "Bonds/stiffness ratio=2.5"
  CHECK "youngs_modulus_relative_error < 2e-3" "poisson_ratio_relative_error < 2e-3")
# Contact bonds (PFC's contact-bond model) on the same lattice, in tension: the pairs are the
# contact springs alone (k_n = 2e10, k_s = 5e9), held together by the bonds; the closed form
# with those stiffnesses (same tolerance as above; measured 1.2e-4 and 1e-4). Without the bonds
# the lattice would come apart under this strain.
cairn_case(bonded_lattice_contact_tension verification/bonded_lattice.prm
  SET "Bonds/type=contact" "Lattice/strain=1e-4" "Contact/shear stiffness=5e9"
  CHECK "youngs_modulus_relative_error < 2e-3" "poisson_ratio_relative_error < 2e-3"
        "abs(youngs_modulus_2d_closed_form_GPa - 2*math.sqrt(3)*2e10*2.5e10/(3*2e10+5e9)/1e9) < 1e-9")
# Flat joints (REFERENCE.md 7.2) on the same lattice, in tension and in compression: each pair
# is its interface alone (it replaces the contact), whose elements under a uniform strain (no
# relative rotation) add up to k_n = E* = 2e10 N/m and k_s = E*/k* = 8e9 N/m per pair; the closed
# form with those (same tolerance as above: affine field, geometric nonlinearity O(eps); measured 1.1e-4
# and 1.3e-4 in both).
# 3 elements: the element count does not enter an affine field.
cairn_case(bonded_lattice_flat_joint_tension verification/bonded_lattice.prm
  SET "Bonds/type=flat joint" "Lattice/strain=1e-4" "Bonds/stiffness ratio=2.5" "Bonds/elements=3"
  CHECK "youngs_modulus_relative_error < 2e-3" "poisson_ratio_relative_error < 2e-3"
        "abs(youngs_modulus_2d_closed_form_GPa - 2*math.sqrt(3)*2e10*2.8e10/(3*2e10+8e9)/1e9) < 1e-9")
cairn_case(bonded_lattice_flat_joint_compression verification/bonded_lattice.prm
  SET "Bonds/type=flat joint" "Lattice/strain=-1e-4" "Bonds/stiffness ratio=2.5"
  CHECK "youngs_modulus_relative_error < 2e-3" "poisson_ratio_relative_error < 2e-3")
