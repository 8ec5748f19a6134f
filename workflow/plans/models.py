"""The tangential models a figure compares, by name, as the inputs that
select them (decks/common/contact_model.in): the paper's rule, the decks'
default (e_t = e: v' = e (v - 2 n (n.v)), disks that do not spin);
frictionless disks (e_t = 1: the tangential velocity kept); Coulomb
friction (mu = 0.5 for disks and walls: a tangential spring with its
slider, disks that spin). A run says which it had (analysis.contact.
model_name, from its CONTACT MODEL line)."""
MODELS = {"rule": {}, "frictionless": {"e_t": 1}, "coulomb": {"mu": 0.5, "mu_wall": 0.5}}


def inputs(name: str) -> dict:
    if name not in MODELS:
        raise ValueError(f"model {name!r}: choose one of {', '.join(MODELS)}")
    return dict(MODELS[name])
