"""Sub-commands of ``lrta-mav`` (see :mod:`lrta_mav.cli`)."""
