"""The studies: one module per kind of case, each registering one :class:`~.base.Study`.

Importing the package imports every module in it, so a new study is one new file here (plus its
tests, docs and a case in ``cases/``); see ``docs/architecture.md``.
"""

import importlib
import pkgutil

from astpe_mdao.studies.base import Study, all_studies, get, register

for _m in pkgutil.iter_modules(__path__):
    if _m.name != "base":
        importlib.import_module(f"{__name__}.{_m.name}")

__all__ = ["Study", "all_studies", "get", "register"]
