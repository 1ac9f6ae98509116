# Per subject and per trial: validate, read onto one clock, filter.


rule validate_subject:
    input:
        subject_inputs,
    output:
        "results/validated/{subject}.txt",
    log:
        "results/logs/validate_subject/{subject}.log",
    params:
        folder=subject_folder,
    script:
        "../scripts/validate_subject.py"


rule ingest_trial:
    input:
        unpack(trial_raw_files),
    output:
        signals="results/ingest/{subject}/{trial}.csv.gz",
        grf="results/ingest/{subject}/{trial}.grf.csv.gz",
        report="results/ingest/{subject}/{trial}.json",
    log:
        "results/logs/ingest_trial/{subject}/{trial}.log",
    script:
        "../scripts/ingest_trial.py"


rule filter_trial:
    input:
        signals="results/ingest/{subject}/{trial}.csv.gz",
        grf="results/ingest/{subject}/{trial}.grf.csv.gz",
        report="results/ingest/{subject}/{trial}.json",
    output:
        signals="results/filtered/{subject}/{trial}.csv.gz",
        grf="results/filtered/{subject}/{trial}.grf.csv.gz",
    log:
        "results/logs/filter_trial/{subject}/{trial}.log",
    script:
        "../scripts/filter_trial.py"
