# Per gait trial: events and normalised cycles.


rule detect_events:
    input:
        signals="results/filtered/{subject}/{trial}.csv.gz",
        grf="results/filtered/{subject}/{trial}.grf.csv.gz",
        report="results/ingest/{subject}/{trial}.json",
    output:
        "results/events/{subject}/{trial}.csv",
    log:
        "results/logs/detect_events/{subject}/{trial}.log",
    script:
        "../scripts/detect_events.py"


rule normalize_cycles:
    input:
        signals="results/filtered/{subject}/{trial}.csv.gz",
        grf="results/filtered/{subject}/{trial}.grf.csv.gz",
        events="results/events/{subject}/{trial}.csv",
        report="results/ingest/{subject}/{trial}.json",
    output:
        cycles="results/cycles/{subject}/{trial}.csv.gz",
        table="results/cycles/{subject}/{trial}.table.csv",
    log:
        "results/logs/normalize_cycles/{subject}/{trial}.log",
    script:
        "../scripts/normalize_cycles.py"
