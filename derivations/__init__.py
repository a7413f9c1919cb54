"""First-principles derivations, one module per thesis chapter topic.

Each module defines ``derive() -> symsusp.codegen.Module``. ``python -m derivations``
(``make derive``) runs them all and writes ``generated/``. Modules are discovered by
name, so a new derivation needs no registration: add ``derivations/<name>.py`` with a
``derive()`` function.
"""
