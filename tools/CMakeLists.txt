# tools: CLIs
