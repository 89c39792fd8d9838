# Owned by the bound/tour engineer: target_sources(evasion_core PRIVATE ...) and tests.
