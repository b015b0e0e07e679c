# hal: filled by the HAL issue
