# boards: filled by the HAL and boards issues
