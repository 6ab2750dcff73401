just a sentence, not an experiment plan
