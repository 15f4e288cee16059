"""The high-fidelity plant (HFM): a Toyota Prius power-split hybrid (``docs/prius.md``).

Modules: :mod:`.params` (all figures, with sources), :mod:`.vehicle` (road load, RK4 motion),
:mod:`.powertrain` (planetary gear, engine, MG1/MG2, battery), :mod:`.ems` (CD-CS energy
management), :mod:`.llc` (low-level PI + feedforward), :mod:`.plant` (:class:`PriusPlant`).

The plant's names load on first use: the plant registry reads the HFM's config class from
:mod:`.params` when the CLI builds its flags, which must not import the model's code.
"""

from sumo_acc._lazy import lazy_attributes
from sumo_acc.plants.prius.params import MODEL_DT, PriusParams

_LAZY = {
    name: "sumo_acc.plants.prius.plant" for name in ("DEFAULT_DELAY", "PriusPlant", "check_delay")
}

__getattr__ = lazy_attributes(__name__, _LAZY)

__all__ = ["DEFAULT_DELAY", "MODEL_DT", "PriusParams", "PriusPlant", "check_delay"]
