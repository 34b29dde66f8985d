<?xml version="1.0" encoding="UTF-8" ?>
<!-- The configuration file of the thesis (appendix D), cleaned of the scan's garbling.
     Run it with: evomotion --config examples/thesis-config.xml --out DIR
     The format, defaults and warnings are described in docs/xml.md. -->
<GENETIC-CONFIG-FILE>
    <GeneticVariables>
        <Generations> 5 </Generations><!-- The Number of Generations to Run for -->
        <PopulationSize> 10 </PopulationSize><!-- The Size of each Population -->
        <MaxNodeGrowth> 200 </MaxNodeGrowth><!-- The Maximum Nodes a Genome can grow for -->
        <GrowthLimitType> SIZE </GrowthLimitType><!-- The Limit used for growth: DEPTH or SIZE-->
        <TournamentSize> 2 </TournamentSize><!-- The Number of Genomes selected for a Tournament -->
        <CrossOverRate> 0.9 </CrossOverRate><!-- The CrossoverRate during Re-Population -->
        <MutationRate> 0.1 </MutationRate><!-- The MutationRate during Re-Population -->
    </GeneticVariables>
    <GeneticOperators>
        <BinaryOperators>
            <BinaryOperator> + </BinaryOperator>
            <BinaryOperator> - </BinaryOperator>
            <BinaryOperator> * </BinaryOperator>
            <BinaryOperator> / </BinaryOperator>
        </BinaryOperators>
        <UnaryOperators>
            <UnaryOperator> ABS </UnaryOperator>
        </UnaryOperators>
        <TernaryOperators>
            <TernaryOperator> IFLZ </TernaryOperator>
        </TernaryOperators>
    </GeneticOperators>
    <Physics>
        <Gravity> -9.81 </Gravity><!-- Default Gravity recommended by ODE -->
    </Physics>
    <Other>
        <MaxSimSteps> 2500 </MaxSimSteps>
    </Other>
</GENETIC-CONFIG-FILE>
