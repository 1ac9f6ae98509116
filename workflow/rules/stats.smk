# Per study and tested metric: Shapiro-Wilk, RM-ANOVA with sphericity, Fisher LSD.


rule compute_stats:
    input:
        "results/metrics/{study}.csv",
    output:
        json="results/stats/{study}/{metric}.json",
        anova="results/stats/{study}/{metric}.anova.csv",
        posthoc="results/stats/{study}/{metric}.posthoc.csv",
        shapiro="results/stats/{study}/{metric}.shapiro.csv",
    log:
        "results/logs/compute_stats/{study}/{metric}.log",
    script:
        "../scripts/compute_stats.py"
