# sweep: grid / random expansion, parallel runner, shards, resume (issue 5).
