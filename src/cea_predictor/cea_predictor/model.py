"""The reduced-order brake model: component modes joined by pressure-dependent contact and friction.

Coordinates are mass-normalised component modes (unit modal mass), so the model is M = I,
C(speed) q' and K(pressure, mu, temperature, pad set, slot) q with a non-symmetric friction part. The derivation is
in docs/cea.md; every parameter comes from a brake model file (config/brakes/*.yaml).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from bench_config import config_path
from cea_predictor import shapes
from cea_predictor.conditions import OperatingConditions
from cea_predictor.errors import CeaError

Array = NDArray[np.float64]

MODEL_FORMAT = 'brake-bench-cea-model'
MODEL_VERSION = 1
TWO_PI = 2.0 * math.pi
RPM_TO_RAD_S = TWO_PI / 60.0
SIDES = {'outer': 1.0, 'inner': -1.0}  # outer pad on the +z (outboard) disc face, inner pad on the -z face


DEFAULT_BRAKE = 'thesis_lcv.yaml'  # the brake of config/brakes/ used when no --model is given


def default_model_path() -> Path:
    """The default brake model file of this repository (config/brakes/thesis_lcv.yaml)."""
    return config_path('brakes', DEFAULT_BRAKE)


@dataclass(frozen=True)
class Dof:
    """One generalised coordinate: a mass-normalised component mode (or pad rigid-body motion, or clip cell DOF)."""

    name: str  # e.g. 'disc 5ND cos', 'outer pad bending', 'caliper 3484 Hz'
    label: str  # dominant-component label reported for modes, e.g. 'disc 5ND', 'pad bending', 'clip'
    component: str  # 'disc', 'pad', 'caliper', 'carrier', 'clip'
    frequency_hz: float  # free (uncoupled) frequency at the reference; 0 for rigid-body pad motions


@dataclass(frozen=True)
class ClipCell:
    """One clip cell's local Hoffmann block on its DOFs u and v [1/s^2] and ear contact stiffness at the reference."""

    u: int  # DOF index with the friction coupling
    v: int  # DOF index with the ear contact
    a: float  # u-u stiffness (mass-normalised)
    d: float  # v-v
    b: float  # u-v
    e_ref: float  # ear contact at the reference pressure (mass-normalised)
    k_ref: float  # the same in N/m (e_ref times the clip mass)


@dataclass(frozen=True)
class Scalars:
    """The per-condition numbers that the matrices depend on (after effects are applied)."""

    pressure_bar: float
    mu: float
    omega_rad_s: float
    disc_freq_factor: float  # disc frequencies relative to the reference temperature
    pad_bending_factor: float
    pad_torsion_factor: float
    pad_freq_offset: float  # relative shift of all pad flexible modes (production scatter)
    modulus_z_pa: float  # friction material Ez actually used
    clip_stiffness_factor: float
    friction_velocity_slope_s_per_m: float
    damping_ratio_disc: float
    slot: str
    gyroscopic: float = 0.0  # share of the rotating disc's gyroscopic coupling included (0 = as the thesis)


class BrakeModel:
    """The assembled reduced-order model of the thesis brake; builds K and C for given operating conditions."""

    def __init__(
        self,
        params: Mapping[str, Any],
        max_frequency_hz: float | None = None,
        extra_nodal_diameters: int = 0,
        contact_points: tuple[int, int] | None = None,
    ) -> None:
        """Build the geometry-dependent (condition-independent) parts of the model.

        Args:
            params: the parsed brake model file (config/brakes/*.yaml).
            max_frequency_hz: keep component modes up to this frequency (default: the file's max_frequency_hz).
            extra_nodal_diameters: add this many ND doublets above the measured ones (frequencies from the
                file's nd_law_exponent), for convergence studies.
            contact_points: (along, across) contact points per pad (default: the file's).
        """
        if params.get('format') != MODEL_FORMAT or params.get('version') != MODEL_VERSION:
            msg = (
                f'model file format/version is {params.get("format")!r}/{params.get("version")!r}, '
                f'expected {MODEL_FORMAT!r}/{MODEL_VERSION}'
            )
            raise CeaError(msg)
        self.params = params
        self.max_frequency_hz = float(max_frequency_hz or params['max_frequency_hz'])
        self.reference = OperatingConditions(**params['reference'])
        self._build(extra_nodal_diameters, contact_points)

    @classmethod
    def load(cls, path: str | Path | None = None, **kwargs: Any) -> BrakeModel:
        """Load the model from its YAML file (default: config/brakes/thesis_lcv.yaml)."""
        path = Path(path) if path is not None else default_model_path()
        try:
            params = yaml.safe_load(path.read_text())
        except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
            msg = f'cannot read model file {path}: {exc}'
            raise CeaError(msg) from exc
        if not isinstance(params, dict):
            msg = f'{path}: not a brake model file (a YAML mapping)'
            raise CeaError(msg)
        try:
            model = cls(params, **kwargs)
        except (KeyError, TypeError, ValueError) as exc:
            msg = f'{path}: missing or malformed field {exc}'
            raise CeaError(msg) from exc
        model.source = str(path)
        return model

    source: str = '<dict>'

    # ------------------------------------------------------------------ construction
    def _build(self, extra_nd: int, contact_points: tuple[int, int] | None) -> None:
        p = self.params
        fmax = self.max_frequency_hz
        disc, pad, cal, car, clips = p['disc'], p['pad'], p['caliper'], p['carrier'], p['clips']
        dofs: list[Dof] = []

        def add(name: str, label: str, component: str, f: float) -> int:
            dofs.append(Dof(name, label, component, float(f)))
            return len(dofs) - 1

        # Disc ND doublets, mounted (hub) stiffening, optional extrapolated doublets.
        nd = {int(k): float(v) for k, v in disc['nodal_diameter_modes_hz'].items()}
        if extra_nd:
            ns = np.array(sorted(nd))
            fs = np.array([nd[n] for n in ns])
            expo = float(disc['nd_law_exponent'])
            coef = float(np.exp(np.mean(np.log(fs) - expo * np.log(ns))))
            for n in range(int(ns.max()) + 1, int(ns.max()) + 1 + extra_nd):
                nd[n] = coef * n**expo
        c_mount = float(disc['mounting_stiffening'])
        splits = disc.get('doublet_split', 0.0)
        factors = disc.get('assembly_factor', 1.0)
        disc_nd: list[tuple[int, int, int]] = []
        for n in sorted(nd):
            split = float(splits.get(n, 0.0) if isinstance(splits, dict) else splits)
            factor = float(factors.get(n, 1.0) if isinstance(factors, dict) else factors)
            f = nd[n] * factor * math.sqrt(1.0 + c_mount / n**2)
            if f > fmax:
                continue
            ic = add(f'disc {n}ND cos', f'disc {n}ND', 'disc', f * (1.0 - split / 2.0))
            is_ = add(f'disc {n}ND sin', f'disc {n}ND', 'disc', f * (1.0 + split / 2.0))
            disc_nd.append((n, ic, is_))
        for f in disc['other_modes_hz']:
            if f <= fmax:
                add(f'disc {f:.0f} Hz', 'disc other', 'disc', f)
        # Pads: rigid normal, pitch, tangential; free-free flexible modes.
        pad_idx: dict[str, dict[str, int]] = {}
        for side in SIDES:
            idx = {
                'normal': add(f'{side} pad normal', 'pad normal', 'pad', 0.0),
                'pitch': add(f'{side} pad pitch', 'pad pitch', 'pad', 0.0),
                'tangential': add(f'{side} pad tangential', 'pad tangential', 'pad', 0.0),
            }
            for key, label in (('bending', 'pad bending'), ('torsion', 'pad torsion'), ('bending2', 'pad 2nd bending')):
                f = float(pad['modes_hz'][key])
                if f <= fmax:
                    idx[key] = add(f'{side} pad {key}', label, 'pad', f)
            pad_idx[side] = idx
        cal_idx = [add(f'caliper {f:.0f} Hz', 'caliper', 'caliper', f) for f in cal['modes_hz'] if f <= fmax]
        car_idx = [add(f'carrier {f:.0f} Hz', 'carrier', 'carrier', f) for f in car['modes_hz'] if f <= fmax]
        cell_idx = []
        for cell in clips['cells']:
            if float(cell['frequency_hz']) > fmax:
                continue
            cell_idx.append(
                (
                    cell,
                    add(f'clip {cell["name"]} u', 'clip', 'clip', cell['frequency_hz']),
                    add(f'clip {cell["name"]} v', 'clip', 'clip', cell['frequency_hz']),
                )
            )
        self.dofs: tuple[Dof, ...] = tuple(dofs)
        ndof = len(dofs)
        self.ndof = ndof
        comp = np.array([d.component for d in dofs])
        self.disc_mask = comp == 'disc'
        self.component_masks = {c: comp == c for c in ('disc', 'pad', 'caliper', 'carrier', 'clip')}
        self.labels = tuple(d.label for d in dofs)
        # Diagonal free stiffness omega^2 and which DOFs each scaling factor applies to.
        self.omega2_ref = np.array([0.0 if d.component == 'clip' else (TWO_PI * d.frequency_hz) ** 2 for d in dofs])
        self.mask_pad_bending = np.array([d.label in ('pad bending', 'pad 2nd bending') for d in dofs])
        self.mask_pad_torsion = np.array([d.label == 'pad torsion' for d in dofs])

        # Geometry of the pad/disc contact points.
        m_d = float(disc['modal_mass_kg'])
        r_m = float(disc['friction_radius_m'])
        h = float(disc['thickness_m'])
        m_p = float(pad['mass_kg'])
        L, W = float(pad['length_m']), float(pad['width_m'])
        J_p = m_p * L**2 / 12.0
        e = float(pad['surface_offset_m'])
        cp = pad['contact_points']
        n_along, n_across = contact_points or (int(cp['along']), int(cp['across']))
        xs = (np.arange(n_along) + 0.5) / n_along * L - L / 2.0
        ys = (np.arange(n_across) + 0.5) / n_across * W - W / 2.0
        X, Y = (grid.ravel() for grid in np.meshgrid(xs, ys, indexing='ij'))
        self.pad_length_m, self.pad_width_m = L, W
        self.point_area = np.full(X.size * 2, L * W / X.size)
        self.point_x = np.concatenate([X, X])
        rows_amp = np.interp(
            Y,
            [ys.min(), ys.max()] if n_across > 1 else [0.0, 1.0],
            [float(disc['inner_row_amplitude']), 1.0] if n_across > 1 else [1.0, 1.0],
        )
        N = np.zeros((2 * X.size, ndof))
        T = np.zeros((2 * X.size, ndof))

        def pad_rows(side: str, x: Array, y: Array, Nb: Array, Tb: Array, back_plate: bool = False) -> None:
            """Fill pad-side normal (pad displacement toward the disc) and tangential amplitudes at points (x, y).

            Tangential amplitudes are those of the friction surface, or of the back plate with back_plate=True.
            """
            sgn = SIDES[side]
            idx = pad_idx[side]
            w_cols: dict[int, Array] = {
                idx['normal']: np.full_like(x, 1.0 / math.sqrt(m_p)),
                idx['pitch']: x / math.sqrt(J_p),
            }
            slope_cols: dict[int, Array] = {idx['pitch']: np.full_like(x, 1.0 / math.sqrt(J_p))}
            xi = (x + L / 2.0) / L
            for key, mode in (('bending', 1), ('bending2', 2)):
                if key in idx:
                    sh, dsh = shapes.free_free_beam(mode, xi)
                    w_cols[idx[key]] = sh / math.sqrt(m_p)
                    slope_cols[idx[key]] = dsh / L / math.sqrt(m_p)
            if 'torsion' in idx:
                sh, dsh = shapes.plate_twist(x, y, L, W)
                w_cols[idx['torsion']] = sh / math.sqrt(m_p)
                slope_cols[idx['torsion']] = dsh / math.sqrt(m_p)
            for col, w in w_cols.items():
                Nb[:, col] += -sgn * w  # compression = side * (w_disc - w_pad)
            Tb[:, idx['tangential']] += 1.0 / math.sqrt(m_p)
            lever = -e if back_plate else e
            for col, slope in slope_cols.items():
                Tb[:, col] += sgn * lever * slope  # friction surface lies e toward the disc: u = -dz * dw/dx

        def disc_rows(side: str, x: Array, radial: Array, Nb: Array, Tb: Array) -> None:
            """Fill disc-side amplitudes: compression from disc out-of-plane motion, surface tangential motion."""
            sgn = SIDES[side]
            theta = x / r_m
            for n, ic, is_ in disc_nd:
                c, s, dc, ds = shapes.disc_nodal_diameter(n, theta, radial)
                Nb[:, ic] += sgn * c / math.sqrt(m_d)
                Nb[:, is_] += sgn * s / math.sqrt(m_d)
                # surface at z = sgn*h/2 moves tangentially by -z/r dw/dtheta; relative slip is pad minus disc
                Tb[:, ic] -= -(sgn * h / 2.0) / r_m * dc / math.sqrt(m_d)
                Tb[:, is_] -= -(sgn * h / 2.0) / r_m * ds / math.sqrt(m_d)

        for k, side in enumerate(SIDES):
            rows = slice(k * X.size, (k + 1) * X.size)
            Nb, Tb = N[rows], T[rows]
            pad_rows(side, X, Y, Nb, Tb)
            disc_rows(side, X, rows_amp, Nb, Tb)
        self.N_contact, self.T_contact = N, T

        # Caliper connections: piston to inner pad centre, fingers to outer pad at +-x_f. Normal: the contact under
        # the clamp force; tangential: the stuck piston/finger-to-back-plate interface (stick stiffness).
        x_f = float(cal['finger_position_m'])
        amps = np.asarray(cal['amplitudes'], dtype=float)
        t_amps = np.asarray(cal.get('tangential_amplitudes', np.zeros_like(amps)), dtype=float)
        conn, conn_t = [], []
        points = (('piston', 'inner', 0.0), ('leading finger', 'outer', -x_f), ('trailing finger', 'outer', x_f))
        for col, (_, side, x) in enumerate(points):
            row_n = np.zeros((1, ndof))
            row_t = np.zeros((1, ndof))
            pad_rows(side, np.array([x]), np.array([0.0]), row_n, row_t, back_plate=True)
            vec = -SIDES[side] * row_n[0]  # pad back-plate displacement (+z)
            vec_t = row_t[0].copy()  # pad back-plate tangential displacement
            for j, i_c in enumerate(cal_idx):
                vec[i_c] -= amps[j, col]  # relative to the caliper's displacement there
                vec_t[i_c] -= t_amps[j, col]
            conn.append(vec)
            conn_t.append(vec_t)
        self.C_piston = conn[0]
        self.C_fingers = np.array(conn[1:])
        self.C_tangential = np.array(conn_t)
        # Carrier abutments: pad tangential motion against carrier abutment motion, through the clip.
        car_amps = np.asarray(car['amplitudes'], dtype=float)
        abut = []
        for side in SIDES:
            for edge in (0, 1):
                vec = np.zeros(ndof)
                vec[pad_idx[side]['tangential']] = 1.0 / math.sqrt(m_p)
                for j, i_c in enumerate(car_idx):
                    vec[i_c] -= car_amps[j, edge]
                abut.append(vec)
        self.C_abutments = np.array(abut)
        self.k_abutment = float(car['abutment_stiffness_n_per_m'])
        # the connections' constant outer products, formed once (stiffness() scales them per condition)
        self.piston_outer = np.outer(self.C_piston, self.C_piston)
        self.fingers_gram = self.C_fingers.T @ self.C_fingers
        self.tangential_gram = self.C_tangential.T @ self.C_tangential
        self.abutment_term = self.k_abutment * (self.C_abutments.T @ self.C_abutments)

        # Clip cells: local Hoffmann blocks a (u-u), b (u-v), d (v-v), ear contact e(p) on v with friction on u,
        # plus the ear's contact with the disc (so the cells are part of the assembly).
        self.cells: list[ClipCell] = []
        Ne = np.zeros((len(cell_idx), ndof))
        Te = np.zeros((len(cell_idx), ndof))
        m_c = float(clips['mass_kg'])
        for r, (cell, iu, iv) in enumerate(cell_idx):
            w0 = TWO_PI * float(cell['frequency_hz'])
            mu_star = float(cell['threshold_mu'])
            g06 = float(cell['growth_at_mu06_per_s'])
            e_ref = 2.0 * w0 * g06 / math.sqrt(mu_star * (0.6 - mu_star)) if mu_star < 0.6 else 1e6
            b = mu_star * e_ref
            self.cells.append(ClipCell(u=iu, v=iv, a=w0**2, d=w0**2 - e_ref, b=b, e_ref=e_ref, k_ref=e_ref * m_c))
            x_ear = np.array([(-1.0 if cell['edge'] == 'leading' else 1.0) * L / 2.0])
            side = cell['pad']
            row_n = np.zeros((1, ndof))
            row_t = np.zeros((1, ndof))
            disc_rows(side, x_ear, np.array([1.0]), row_n, row_t)
            row_n[0, iv] += 1.0 / math.sqrt(m_c)  # v > 0 presses the ear toward the disc
            row_t[0, iu] += 1.0 / math.sqrt(m_c)
            Ne[r], Te[r] = row_n[0], row_t[0]
        self.N_ear, self.T_ear = Ne, Te
        self.disc_nd = tuple(disc_nd)
        self.pad_idx = pad_idx

        # Gyroscopic coupling of each rotating-disc doublet (space-fixed frame): G = 2 n Omega [[0, -1], [1, 0]].
        G = np.zeros((ndof, ndof))
        for n, ic, is_ in disc_nd:
            G[ic, is_] = -2.0 * n
            G[is_, ic] = 2.0 * n
        self.G_unit = G
        # Slot geometry: share of each contact strip removed by the slots of each design.
        sl = p['slots']
        self.slot_open = {}
        strip = L / n_along
        for design, positions in sl['positions_m'].items():
            keep = np.ones(self.point_x.size)
            for xs_ in positions:
                lo, hi = xs_ - sl['width_m'] / 2.0, xs_ + sl['width_m'] / 2.0
                overlap = np.clip(
                    np.minimum(self.point_x + strip / 2, hi) - np.maximum(self.point_x - strip / 2, lo), 0.0, None
                )
                keep -= overlap / strip
            self.slot_open[design] = keep
        # Bending-frequency drop from slots: Rayleigh quotient with the friction layer's bending stiffness removed
        # over the slot width in proportion to the removed depth.
        share = float(pad['friction_layer_bending_share'])
        depth_ratio = float(sl['depth_m']) / float(pad['friction_layer_thickness_m'])
        self.slot_bending_factor = {}
        grid = np.linspace(0.0, 1.0, 4001)
        for design, positions in sl['positions_m'].items():
            factors = []
            for mode in (1, 2):
                curv2 = shapes.free_free_beam_curvature(mode, grid) ** 2
                loss = 0.0
                for xs_ in positions:
                    xi = (xs_ + L / 2.0) / L
                    loss += (
                        share
                        * (1.0 - (1.0 - depth_ratio) ** 3)
                        * float(np.interp(xi, grid, curv2))
                        * (sl['width_m'] / L)
                        / float(np.mean(curv2))
                    )
                factors.append(math.sqrt(max(1.0 - loss, 0.1)))
            self.slot_bending_factor[design] = tuple(factors)
        self.mask_pad_bending1 = np.array([d.label == 'pad bending' for d in dofs])
        self.mask_pad_bending2 = np.array([d.label == 'pad 2nd bending' for d in dofs])

    # ------------------------------------------------------------------ per-condition assembly
    def contact_stiffness(self, s: Scalars) -> Array:
        """Normal stiffness of each pad/disc contact point [N/m]: rough contact in series with the friction layer."""
        c = self.params['contact']
        p_ref = self.reference.pressure_bar
        kappa = float(c['stiffness_ref_n_per_m3']) * (s.pressure_bar / p_ref) ** float(c['pressure_exponent'])
        frac = float(c['area_fraction_min']) + (1.0 - float(c['area_fraction_min'])) * (
            1.0 - math.exp(-s.pressure_bar / float(c['area_pressure_scale_bar']))
        )
        half = self.pad_length_m / 2.0
        edge = float(c['area_edge_width'])
        active = 1.0 / (1.0 + np.exp((np.abs(self.point_x) / half - frac) / edge))
        area = self.point_area * self.slot_open[s.slot]
        k_c = kappa * area * active
        h_fm = float(self.params['pad']['friction_layer_thickness_m'])
        k_fm = s.modulus_z_pa * area / h_fm
        with np.errstate(invalid='ignore', divide='ignore'):
            k = np.where(k_c > 0, k_c * k_fm / (k_c + k_fm), 0.0)
        return k

    def connection_stiffness(self, s: Scalars) -> tuple[float, float]:
        """Piston and (each) finger contact stiffness at the pressure [N/m]."""
        cal = self.params['caliper']
        ratio = (s.pressure_bar / self.reference.pressure_bar) ** float(cal['pressure_exponent'])
        return float(cal['piston_stiffness_ref_n_per_m']) * ratio, float(cal['finger_stiffness_ref_n_per_m']) * ratio

    def stiffness(self, s: Scalars) -> Array:
        """K (mass-normalised, non-symmetric) at the given scalars."""
        diag = self.omega2_ref.copy()
        diag[self.disc_mask] *= s.disc_freq_factor**2
        b1, b2 = self.slot_bending_factor[s.slot]
        diag[self.mask_pad_bending1] *= (s.pad_bending_factor * b1 * (1.0 + s.pad_freq_offset)) ** 2
        diag[self.mask_pad_bending2] *= (s.pad_bending_factor * b2 * (1.0 + s.pad_freq_offset)) ** 2
        diag[self.mask_pad_torsion] *= (s.pad_torsion_factor * (1.0 + s.pad_freq_offset)) ** 2
        K = np.diag(diag)
        k = self.contact_stiffness(s)
        N, T = self.N_contact, self.T_contact
        K += N.T @ (k[:, None] * N)
        K -= s.mu * (T.T @ (k[:, None] * N))
        k_pis, k_fin = self.connection_stiffness(s)
        K += k_pis * self.piston_outer
        K += k_fin * self.fingers_gram
        k_stick = float(self.params['caliper'].get('tangential_stiffness_ref_n_per_m', 0.0)) * (
            s.pressure_bar / self.reference.pressure_bar
        ) ** float(self.params['caliper']['pressure_exponent'])
        if k_stick:
            K += k_stick * self.tangential_gram
        K += self.abutment_term
        ratio = (s.pressure_bar / self.reference.pressure_bar) ** float(self.params['clips']['pressure_exponent'])
        m_c = float(self.params['clips']['mass_kg'])
        k_ear = np.empty(len(self.cells))
        for r, cell in enumerate(self.cells):
            u, v = cell.u, cell.v
            f = s.clip_stiffness_factor
            K[u, u] += cell.a * f
            K[v, v] += cell.d * f
            K[u, v] += cell.b * f
            K[v, u] += cell.b * f
            k_ear[r] = cell.e_ref * m_c * ratio
        Ne, Te = self.N_ear, self.T_ear
        K += Ne.T @ (k_ear[:, None] * Ne)
        K -= s.mu * (Te.T @ (k_ear[:, None] * Ne))
        return K

    def damping(self, s: Scalars) -> Array:
        """C (mass-normalised): gyroscopic disc term, material damping and friction-velocity damping."""
        C = (s.gyroscopic * s.omega_rad_s) * self.G_unit
        if s.damping_ratio_disc > 0.0:
            ratios = {'disc': 1.0, 'pad': 10.0, 'caliper': 3.0, 'carrier': 3.0, 'clip': 3.0}
            zeta = np.zeros(self.ndof)
            for comp, mask in self.component_masks.items():
                zeta[mask] = ratios[comp] * s.damping_ratio_disc
            # proportional to each DOF's own stiffness including contact (rigid pad motions damped on their springs)
            K = self.stiffness(s)
            omega = np.sqrt(np.abs(np.diag(K)))
            C = C + np.diag(2.0 * zeta * omega)
        if s.friction_velocity_slope_s_per_m != 0.0:
            clamp = s.pressure_bar * 1e5 * float(self.params['piston_area_m2'])
            k = self.contact_stiffness(s)
            share = k / max(k.sum(), 1e-30) * 2.0  # static normal force of each point (both pads carry the clamp)
            n0 = clamp * share
            T = self.T_contact
            C = C + s.friction_velocity_slope_s_per_m * (T.T @ (n0[:, None] * T))
        return C
