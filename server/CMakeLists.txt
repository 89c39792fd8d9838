# evasion-server (owned by the server engineer).
