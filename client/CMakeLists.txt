# evasion CLI (owned by the CLI engineer).
