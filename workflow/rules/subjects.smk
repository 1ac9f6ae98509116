# One job per subject: read (and so validate) every raw file of the subject once, then run
# every step on each trial and write each step's tables (gaitstats.workflow.jobs says why one job).


for _subject in SUBJECTS:

    rule:
        name:
            f"process_{_subject}"
        input:
            subject_raw_files(_subject),
        output:
            subject_output_files(_subject),
        log:
            f"results/logs/process_subject/{_subject}.log",
        benchmark:
            f"results/benchmarks/process_subject/{_subject}.tsv"
        priority: subject_priority(_subject)
        group:
            "subjects"
        params:
            subject=_subject,
            settings=subject_settings(_subject),
            software=SOFTWARE,
        script:
            "../scripts/process_subject.py"
