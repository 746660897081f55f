"""LIGGGHTS-PUBLIC 3.8 decks for the chute: ``inputs/liggghts/in.chute.tmpl`` and
``in.resume.tmpl``.

Same geometry, constants and cadence as the LAMMPS deck (:mod:`granular_cg.dem.context`);
what differs is engine syntax: material constants as ``fix property/global`` matrices
(``model hooke/stiffness``), insertion by ``fix insert/pack`` with overlap checks, a
``label``/``jump`` loop instead of ``fix halt``, and seeds that are primes above 10000.
"""

from __future__ import annotations

from granular_cg.dem.context import common_context
from granular_cg.dem.deck import format_value, render
from granular_cg.dem.layout import Layout
from granular_cg.dem.params import ChuteParams, SpeciesSpec, derived_seeds

ENGINE = "liggghts"
PARTICLE_COLUMNS = "id type radius mass x y z vx vy vz omegax omegay omegaz fx fy fz".split()
#: compute pair/gran/local pos id force delta: 6 + 3 + 3 + 1 columns
CONTACT_COLUMN_COUNT = 13
SETTLE_CHUNK_STEPS = 100


def matrix(value: float, ntypes: int) -> str:
    """A ``peratomtypepair`` matrix with the same value for every pair of types."""
    return " ".join([format_value(float(value))] * (ntypes * ntypes))


def species_block(species: list[SpeciesSpec], seeds: list[int]) -> str:
    """Insert each species by ``fix insert/pack`` (overlap-checked) and check its count.

    insert/pack fills the region up to a total number of particles (all types), so the
    target of species k is the running total N_1 + ... + N_k.
    """
    lines, total = [], 0
    for k, s in enumerate(species):
        t_seed, d_seed, i_seed = seeds[3 * k:3 * k + 3]
        total += s.count
        lab = s.label
        lines += [
            f"# species {lab}: d = {s.diameter:.12g}, rho = {s.density:.12g}, N = {s.count}",
            f"fix             pts{lab} all particletemplate/sphere {t_seed} atom_type {lab} "
            f"density constant {format_value(s.density)} radius constant "
            f"{format_value(s.diameter / 2)}",
            f"fix             pdd{lab} all particledistribution/discrete {d_seed} 1 pts{lab} 1.0",
            f"fix             ins{lab} all insert/pack seed {i_seed} distributiontemplate "
            f"pdd{lab} maxattempt 1000 insert_every once overlapcheck yes all_in yes "
            f"vel constant 0. 0. 0. particles_in_region {total} region insert",
            "run             1",
            f"unfix           ins{lab}",
            f"group           species{lab} type {lab}",
            f"variable        n{lab} equal count(species{lab})",
            f'if "${{n{lab}}} < {s.count}" then &',
            f"  \"print 'ERROR: granflow: only ${{n{lab}}} of {s.count} particles of species "
            f"{lab} inserted without overlaps; use a larger box or fewer particles'\" &",
            '  "quit"',
        ]
    return "\n".join(lines)


def formats(ntypes: int) -> dict[str, str]:
    """Full-precision line formats for the particle and contact dumps."""
    ints = {"id", "type"}
    particle = " ".join("%d" if c in ints else "%.12g" for c in PARTICLE_COLUMNS)
    contact = " ".join(["%.12g"] * 6 + ["%.0f"] * 3 + ["%.12g"] * 4)  # local values are doubles
    return {"particle_format": particle, "contact_format": contact}


def liggghts_context(p: ChuteParams, layout: Layout, species: list[SpeciesSpec]) -> dict:
    ctx = common_context(p, layout, species)
    n = int(ctx["ntypes"])
    seeds = derived_seeds(p.seed, 3 + 3 * len(species))
    ctx.update(seed_template_base=seeds[0], seed_dist_base=seeds[1], seed_base=seeds[2])
    ctx.update(kn_matrix=matrix(ctx["k_n"], n), kt_matrix=matrix(ctx["k_t"], n),
               mu_matrix=matrix(ctx["friction"], n), settle_mu_matrix=matrix(0.0, n),
               gn_matrix=matrix(ctx["gamma_n_per_mass"], n),
               gt_matrix=matrix(ctx["gamma_t_per_mass"], n),
               settle_gn_matrix=matrix(ctx["settle_gamma_n_per_mass"], n),
               settle_gt_matrix=matrix(ctx["settle_gamma_t_per_mass"], n),
               settle_chunk_steps=SETTLE_CHUNK_STEPS,
               settle_chunks=max(1, layout.settle_steps // SETTLE_CHUNK_STEPS))
    ctx.update(formats(n))
    ctx["seeds"] = seeds
    return ctx


def chute_deck(p: ChuteParams, layout: Layout, species: list[SpeciesSpec]) -> str:
    """The full deck: base, insertion, chute run (``in.chute``)."""
    ctx = liggghts_context(p, layout, species)
    ctx["create_species"] = species_block(species, ctx["seeds"][3:])
    ctx["outputs"] = render(ENGINE, "outputs.tmpl", ctx)
    return render(ENGINE, "in.chute.tmpl", ctx)


def resume_deck(p: ChuteParams, layout: Layout, species: list[SpeciesSpec],
                restart_file: str, restart_step: int) -> str:
    """A deck continuing from ``restart_file`` (written at ``restart_step``) up to t_end."""
    ctx = liggghts_context(p, layout, species)
    ctx.update(restart_file=restart_file, first_new_step=restart_step + 1)
    ctx["outputs"] = render(ENGINE, "outputs.tmpl", ctx)
    return render(ENGINE, "in.resume.tmpl", ctx)
