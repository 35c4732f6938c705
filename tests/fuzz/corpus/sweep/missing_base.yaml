base: nowhere.yaml
