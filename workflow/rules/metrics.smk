# Per trial: metrics and Lyapunov exponents; per study: the joined tables.


rule compute_trial_metrics:
    input:
        unpack(trial_metric_inputs),
    output:
        "results/metrics/{subject}/{trial}.csv",
    log:
        "results/logs/compute_trial_metrics/{subject}/{trial}.log",
    script:
        "../scripts/compute_trial_metrics.py"


rule estimate_lyapunov:
    input:
        signals="results/filtered/{subject}/{trial}.csv.gz",
        cycles="results/cycles/{subject}/{trial}.csv.gz",
        table="results/cycles/{subject}/{trial}.table.csv",
    output:
        summary="results/lyapunov/{subject}/{trial}.json",
        portrait="results/portrait/{subject}/{trial}.csv.gz",
    log:
        "results/logs/estimate_lyapunov/{subject}/{trial}.log",
    script:
        "../scripts/estimate_lyapunov.py"


rule collect_study_metrics:
    input:
        study_metric_tables,
    output:
        "results/metrics/{study}.csv",
    log:
        "results/logs/collect_study_metrics/{study}.log",
    script:
        "../scripts/collect_study_metrics.py"


rule collect_curves:
    input:
        unpack(study_cycle_tables),
    output:
        "results/curves/{study}.csv",
    log:
        "results/logs/collect_curves/{study}.log",
    params:
        trials=study_gait_trials,
    script:
        "../scripts/collect_curves.py"


rule collect_lyapunov:
    input:
        unpack(study_lyapunov_files),
    output:
        table=report(
            "results/lyapunov/{study}.csv",
            caption="../report/lyapunov_table.rst",
            category="Lyapunov exponents",
        ),
        portrait="results/portrait/{study}.csv",
    log:
        "results/logs/collect_lyapunov/{study}.log",
    script:
        "../scripts/collect_lyapunov.py"
